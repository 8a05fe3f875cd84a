# Yost Labs 3-Space 2.x driver (issue 3).

# The pure protocol codec: bytes in, typed values out; no I/O, Eigen only. Tests and the
# benchmark link it directly.
add_library(steadyhand_yost_codec STATIC
  codec.cpp
  clock_mapper.cpp
)
steadyhand_layer_includes(steadyhand_yost_codec drivers)  # part of the drivers layer
target_link_libraries(steadyhand_yost_codec PUBLIC Eigen3::Eigen)
steadyhand_warnings(steadyhand_yost_codec)

# The serial port list (sh_enumerate_serial_ports) is always there; without the driver it
# says SH_ERROR_UNSUPPORTED.
target_sources(steadyhand_drivers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/port_list.cpp)

if(NOT STEADYHAND_WITH_YOST)
  return()
endif()

# Transports, the command conversation and the driver live in the core library. Windows has
# its own serial transport (serial_win32.cpp, docs/windows.md) and no libserialport.
if(WIN32)
  target_sources(steadyhand_drivers PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/serial_win32.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/device.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/yost_driver.cpp
  )
  target_link_libraries(steadyhand_drivers PUBLIC steadyhand_yost_codec)
  target_compile_definitions(steadyhand_drivers PRIVATE SH_WITH_YOST=1)
  return()
endif()
target_sources(steadyhand_drivers PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/serialport_api.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/transport_serialport.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/transport_termios.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/device.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/yost_driver.cpp
)
# libserialport is never linked: serialport_api.cpp loads it with dlopen when a port is listed
# or opened (only its header is needed to build), so the library runs without it.
target_include_directories(steadyhand_drivers SYSTEM PUBLIC ${SERIALPORT_INCLUDE_DIRS})
target_link_libraries(steadyhand_drivers PUBLIC steadyhand_yost_codec ${CMAKE_DL_LIBS})
target_compile_definitions(steadyhand_drivers PRIVATE SH_WITH_YOST=1)
