# Applies STEADYHAND_SANITIZE to everything built after this point.
if(STEADYHAND_SANITIZE)
  string(REPLACE ";" "," _sh_san "${STEADYHAND_SANITIZE}")
  add_compile_options(-fsanitize=${_sh_san} -fno-omit-frame-pointer -fno-sanitize-recover=all -g)
  add_link_options(-fsanitize=${_sh_san})
  message(STATUS "steadyhand: sanitizers ${_sh_san}")
endif()

# Fuzz builds (clang): coverage instrumentation for libFuzzer on everything we compile.
option(STEADYHAND_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(STEADYHAND_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "STEADYHAND_FUZZ needs clang (preset 'fuzz' uses clang-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
