# `steadyhand record` and `steadyhand export` (docs/recording.md).
target_sources(steadyhand_cli PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/cmd_record.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cmd_export.cpp)
target_compile_definitions(steadyhand_cli PRIVATE SH_CLI_WITH_RECORD=1)
target_link_libraries(steadyhand_cli PRIVATE nlohmann_json::nlohmann_json)
