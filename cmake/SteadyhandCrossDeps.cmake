# Dependencies of a Windows cross build (mingw-w64 on Linux, docs/windows.md): there are no
# mingw packages of them here, so
# - the header-only ones (Eigen, nlohmann-json, stb) come from the build machine's Debian packages
#   through a private include folder that holds only their headers (adding /usr/include itself
#   would put glibc's headers before mingw's);
# - GoogleTest is compiled from Debian's sources (/usr/src/googletest, package googletest)
#   with the cross compiler, for the tests run under Wine (tests/windows).
# Defines the same targets the native build gets from find_package: Eigen3::Eigen,
# nlohmann_json::nlohmann_json, GTest::gtest and GTest::gtest_main.
set(STEADYHAND_HOST_INCLUDE_DIR /usr/include CACHE PATH
    "Where the build machine's Eigen (eigen3/) and nlohmann-json (nlohmann/) headers are")
set(STEADYHAND_GTEST_SOURCE_DIR /usr/src/googletest CACHE PATH
    "GoogleTest sources compiled with the cross compiler (Debian package googletest)")

set(sh_cross_inc ${PROJECT_BINARY_DIR}/cross_include)
file(MAKE_DIRECTORY ${sh_cross_inc})
set(STEADYHAND_CROSS_INCLUDE_DIR ${sh_cross_inc})
foreach(pair "eigen3/Eigen:Eigen" "eigen3/unsupported:unsupported" "nlohmann:nlohmann" "stb:stb")
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 from)
  list(GET pair 1 to)
  if(NOT EXISTS ${STEADYHAND_HOST_INCLUDE_DIR}/${from})
    message(FATAL_ERROR "steadyhand: ${STEADYHAND_HOST_INCLUDE_DIR}/${from} not found "
                        "(install libeigen3-dev, nlohmann-json3-dev and libstb-dev)")
  endif()
  if(NOT EXISTS ${sh_cross_inc}/${to})
    file(CREATE_LINK ${STEADYHAND_HOST_INCLUDE_DIR}/${from} ${sh_cross_inc}/${to} SYMBOLIC)
  endif()
endforeach()
add_library(Eigen3::Eigen INTERFACE IMPORTED)
set_target_properties(Eigen3::Eigen PROPERTIES INTERFACE_INCLUDE_DIRECTORIES ${sh_cross_inc}
                                               INTERFACE_SYSTEM_INCLUDE_DIRECTORIES ${sh_cross_inc})
add_library(nlohmann_json::nlohmann_json INTERFACE IMPORTED)
set_target_properties(nlohmann_json::nlohmann_json PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES ${sh_cross_inc} INTERFACE_SYSTEM_INCLUDE_DIRECTORIES ${sh_cross_inc})

# GoogleTest: a static library of its own sources, only when the tests are built.
macro(steadyhand_cross_gtest)
  if(NOT EXISTS ${STEADYHAND_GTEST_SOURCE_DIR}/googletest/src/gtest-all.cc)
    message(FATAL_ERROR "steadyhand: no GoogleTest sources in ${STEADYHAND_GTEST_SOURCE_DIR} "
                        "(install googletest)")
  endif()
  set(gt ${STEADYHAND_GTEST_SOURCE_DIR}/googletest)
  add_library(steadyhand_cross_gtest STATIC ${gt}/src/gtest-all.cc)
  target_include_directories(steadyhand_cross_gtest SYSTEM PUBLIC ${gt}/include)
  target_include_directories(steadyhand_cross_gtest PRIVATE ${gt})
  target_link_libraries(steadyhand_cross_gtest PUBLIC Threads::Threads)
  add_library(steadyhand_cross_gtest_main STATIC ${gt}/src/gtest_main.cc)
  target_link_libraries(steadyhand_cross_gtest_main PUBLIC steadyhand_cross_gtest)
  add_library(GTest::gtest ALIAS steadyhand_cross_gtest)
  add_library(GTest::gtest_main ALIAS steadyhand_cross_gtest_main)
endmacro()
