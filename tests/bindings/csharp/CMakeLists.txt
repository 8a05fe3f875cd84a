# The Unity package outside Unity:
#  - unity_package_check: package.json / asmdef / .meta checker (Python, standard library), and
#    its self-test (it must catch broken copies of the package);
#  - csharp_binding: the plain C# layer + interop (unity_plugin/Runtime/{Interop,Core}, the
#    cube task's binding among them), compiled with mcs (C# 7.2) and run with mono against the freshly built
#    libsteadyhand.so; UnityDecisionTests.cs tests the decisions the components (which need
#    UnityEngine and are not compiled here) leave to that layer. Needs mono-mcs + mono-runtime; skipped (with a message) without them and in
#    sanitizer builds (mono cannot load a sanitized .so).
set(_pkg ${PROJECT_SOURCE_DIR}/unity_plugin)

find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME unity_package_check
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_unity_package.py
                   --package ${_pkg} --version ${PROJECT_VERSION})
  add_test(NAME unity_package_check_selftest
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_unity_package.py
                   --self-test --package ${_pkg} --version ${PROJECT_VERSION})
  set_tests_properties(unity_package_check unity_package_check_selftest PROPERTIES
                       TIMEOUT 60 LABELS "bindings;unity")
else()
  message(STATUS "steadyhand: Unity package checker skipped: python3 not found")
endif()

if(STEADYHAND_SANITIZE)
  message(STATUS "steadyhand: C# binding test skipped: mono cannot load a sanitized "
                 "libsteadyhand.so (STEADYHAND_SANITIZE=${STEADYHAND_SANITIZE}); it runs in the plain build")
  return()
endif()
find_program(STEADYHAND_MCS mcs)
find_program(STEADYHAND_MONO mono)
if(NOT STEADYHAND_MCS OR NOT STEADYHAND_MONO)
  message(STATUS "steadyhand: C# binding test skipped: mcs/mono not found "
                 "(apt-get install mono-mcs mono-runtime)")
  return()
endif()

file(GLOB _plain CONFIGURE_DEPENDS ${_pkg}/Runtime/Interop/*.cs ${_pkg}/Runtime/Core/*.cs)
set(_sources ${_plain} ${CMAKE_CURRENT_SOURCE_DIR}/BindingTests.cs
             ${CMAKE_CURRENT_SOURCE_DIR}/UnityDecisionTests.cs)
set(_exe ${CMAKE_CURRENT_BINARY_DIR}/csharp_binding_tests.exe)
add_custom_command(OUTPUT ${_exe}
  COMMAND ${STEADYHAND_MCS} -nologo -langversion:7.2 -unsafe -warnaserror -debug
          -r:System.Core.dll -out:${_exe} ${_sources}
  DEPENDS ${_sources}
  COMMENT "mcs: Unity package plain C# layer + binding tests"
  VERBATIM)
add_custom_target(csharp_binding_tests ALL DEPENDS ${_exe} steadyhand)
add_test(NAME csharp_binding
  COMMAND ${STEADYHAND_MONO} --debug ${_exe}
          --abi ${PROJECT_SOURCE_DIR}/tests/api/abi_layout.h
          --header ${PROJECT_SOURCE_DIR}/native/include/steadyhand/steadyhand.h
          --version ${PROJECT_VERSION})
set_tests_properties(csharp_binding PROPERTIES
  ENVIRONMENT "LD_LIBRARY_PATH=$<TARGET_FILE_DIR:steadyhand>"
  TIMEOUT 240 LABELS "bindings;unity")
