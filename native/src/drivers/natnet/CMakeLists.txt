# NatNet (OptiTrack Motive) client. The pure protocol code (parser, client encoder, clock
# alignment) is its own small library so it builds and tests without the core;
# the driver itself joins the drivers layer (steadyhand_drivers).
add_library(steadyhand_natnet_proto STATIC
  natnet_parser.cpp
  natnet_client_encoder.cpp
  natnet_clock.cpp
)
steadyhand_layer_includes(steadyhand_natnet_proto drivers)  # part of the drivers layer
target_link_libraries(steadyhand_natnet_proto PUBLIC steadyhand_base)  # its UDP socket
target_compile_definitions(steadyhand_natnet_proto PRIVATE
  SH_NATNET_APP_VERSION_MAJOR=${PROJECT_VERSION_MAJOR}
  SH_NATNET_APP_VERSION_MINOR=${PROJECT_VERSION_MINOR}
  SH_NATNET_APP_VERSION_PATCH=${PROJECT_VERSION_PATCH})
steadyhand_warnings(steadyhand_natnet_proto)

target_sources(steadyhand_drivers PRIVATE natnet_driver.cpp)
target_link_libraries(steadyhand_drivers PUBLIC steadyhand_natnet_proto)
target_compile_definitions(steadyhand_drivers PRIVATE SH_WITH_NATNET=1)
