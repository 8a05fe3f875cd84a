# Warning flags for steadyhand's own targets (never exported to users' builds).
function(steadyhand_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE
      -Wall -Wextra            # the usual set
      -Wpedantic               # stay within ISO C/C++
      -Wshadow                 # a local hiding another name
      -Wconversion -Wno-sign-conversion  # narrowing float/int conversions
      -Wcast-qual -Wformat=2 -Wundef
      $<$<COMPILE_LANGUAGE:CXX>:-Wnon-virtual-dtor -Woverloaded-virtual>)
    if(STEADYHAND_WARNINGS_AS_ERRORS)
      target_compile_options(${target} PRIVATE -Werror)
      if(MINGW)
        # mingw-w64 GCC 12 at -O3 reports a false -Wstringop-overflow inside libstdc++'s
        # std::copy (stl_algobase.h); it stays a warning there (docs/windows.md).
        target_compile_options(${target} PRIVATE -Wno-error=stringop-overflow)
      endif()
    endif()
  endif()
endfunction()
