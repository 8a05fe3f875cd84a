# Windows x64 from Linux with mingw-w64 (Debian 12: g++-mingw-w64-x86-64-posix), the "posix"
# thread flavour of GCC so that std::thread and std::mutex work (docs/windows.md).
#   cmake --preset windows-cross
set(CMAKE_SYSTEM_NAME Windows)
set(CMAKE_SYSTEM_PROCESSOR x86_64)
set(STEADYHAND_MINGW_TRIPLE x86_64-w64-mingw32)
set(CMAKE_C_COMPILER ${STEADYHAND_MINGW_TRIPLE}-gcc-posix)
set(CMAKE_CXX_COMPILER ${STEADYHAND_MINGW_TRIPLE}-g++-posix)
set(CMAKE_RC_COMPILER ${STEADYHAND_MINGW_TRIPLE}-windres)
set(CMAKE_OBJDUMP ${STEADYHAND_MINGW_TRIPLE}-objdump)

# Libraries and headers for the target come from the mingw sysroot only; programs (python,
# bash) from the build machine. Header-only host packages (Eigen, nlohmann-json) are taken in
# by cmake/SteadyhandCrossDeps.cmake, never through /usr/include.
set(CMAKE_FIND_ROOT_PATH /usr/${STEADYHAND_MINGW_TRIPLE})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Every binary needs only Windows' own DLLs: libgcc, libstdc++ and winpthread are linked in
# statically (-static makes the linker take libwinpthread.a, not the DLL's import library;
# the Windows system libraries are import libraries either way). tests/windows checks the
# imports of each shipped binary with objdump.
foreach(kind EXE SHARED MODULE)
  set(CMAKE_${kind}_LINKER_FLAGS_INIT "-static -static-libgcc -static-libstdc++")
endforeach()
