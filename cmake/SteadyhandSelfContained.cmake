# Shipped binaries depend only on what every target system has (docs/packaging.md): on Linux
# glibc's libc, libm, libpthread, libdl and the loader. libstdc++ and libgcc are linked
# statically; the export maps keep their symbols inside. Sanitizer builds cannot link
# libstdc++ statically beside the sanitizer runtimes, so there (and for other compilers) the
# flags are not applied and tests/package's dependency check is not registered.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU"
   AND STEADYHAND_SANITIZE STREQUAL "" AND NOT STEADYHAND_FUZZ)
  set(STEADYHAND_SELF_CONTAINED ON)
else()
  set(STEADYHAND_SELF_CONTAINED OFF)
endif()

function(steadyhand_self_contained target)
  if(STEADYHAND_SELF_CONTAINED)
    target_link_options(${target} PRIVATE -static-libstdc++ -static-libgcc)
    # A shipped library with a symbol nobody defines would fail only when a user loads it:
    # refuse to link it instead (a layer missing from a link line, say).
    get_target_property(type ${target} TYPE)
    if(type STREQUAL "SHARED_LIBRARY")
      target_link_options(${target} PRIVATE LINKER:--no-undefined)
    endif()
    set_property(GLOBAL APPEND PROPERTY STEADYHAND_SHIPPED_TARGETS ${target})
  endif()
endfunction()

# The libserialport file that travels with the shipped binaries (LGPL-3.0, unmodified, loaded
# with dlopen: THIRDPARTY.md). Empty without the Yost driver or off Linux.
set(STEADYHAND_SERIALPORT_FILE "")
if(STEADYHAND_WITH_YOST AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  find_library(STEADYHAND_SERIALPORT_SO NAMES libserialport.so.0 serialport
               HINTS ${SERIALPORT_LIBRARY_DIRS})
  if(STEADYHAND_SERIALPORT_SO)
    get_filename_component(STEADYHAND_SERIALPORT_FILE "${STEADYHAND_SERIALPORT_SO}" REALPATH)
  endif()
endif()

# Installs that file as `name` into `destination` of install component `component`.
function(steadyhand_install_serialport destination name component)
  if(STEADYHAND_SERIALPORT_FILE)
    install(FILES ${STEADYHAND_SERIALPORT_FILE} DESTINATION ${destination} RENAME ${name}
            COMPONENT ${component} ${ARGN})
  endif()
endfunction()
