# The layering of native/src (docs/architecture.md "Layers"): every include allowed by the
# picture, and the check's own test (a forbidden include put into a copy must be reported).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layers.every_include_is_allowed
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py check
                 ${PROJECT_SOURCE_DIR}/native/src)
add_test(NAME layers.a_forbidden_include_is_reported
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py self-test
                 ${PROJECT_SOURCE_DIR}/native/src)
set_tests_properties(layers.every_include_is_allowed layers.a_forbidden_include_is_reported
                     PROPERTIES LABELS layers TIMEOUT 60)
