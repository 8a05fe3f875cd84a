# The `replay:` source: plays a recording (native/src/record, docs/recording.md) back through
# the same threads, filter and skeleton as live sources.
target_sources(steadyhand_drivers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/replay_driver.cpp)
target_compile_definitions(steadyhand_drivers PRIVATE SH_WITH_REPLAY=1)
