# The layering of native/src (docs/architecture.md "Layers"): every include allowed by the
# picture, every link edge of the layer libraries too, and the checks' own tests (a forbidden
# include put into a copy, a forbidden edge added to the list, must be reported).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layers.every_include_is_allowed
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py check
                 ${PROJECT_SOURCE_DIR}/native/src)
add_test(NAME layers.a_forbidden_include_is_reported
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py self-test
                 ${PROJECT_SOURCE_DIR}/native/src)
add_test(NAME layers.every_link_is_allowed
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py links
                 ${PROJECT_BINARY_DIR}/generated/layer_links.txt)
add_test(NAME layers.a_forbidden_link_is_reported
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py links-self-test
                 ${PROJECT_BINARY_DIR}/generated/layer_links.txt)
add_test(NAME layers.each_layer_compiles_against_only_its_own_root
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py roots
                 ${PROJECT_BINARY_DIR}/layer_include ${CMAKE_CXX_COMPILER}
                 -I${PROJECT_SOURCE_DIR}/native/include -I${PROJECT_BINARY_DIR}/generated/include)
set_tests_properties(layers.every_include_is_allowed layers.a_forbidden_include_is_reported
                     layers.every_link_is_allowed layers.a_forbidden_link_is_reported
                     layers.each_layer_compiles_against_only_its_own_root
                     PROPERTIES LABELS layers TIMEOUT 60)
