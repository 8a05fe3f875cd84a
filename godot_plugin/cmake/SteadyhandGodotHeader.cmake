# Where Godot's gdextension_interface.h is (shared by godot_plugin/ and tests/bindings/godot/).
# tools/fetch-godot-header.sh puts the 4.1-4.4 headers under build/godot-api/<version>/; the
# extension is compiled against the 4.3 one (it uses nothing newer than 4.2 unless the running
# engine is 4.3+). Sets STEADYHAND_GODOT_HEADER_FOUND.
set(STEADYHAND_GODOT_HEADER_DIR "${PROJECT_SOURCE_DIR}/build/godot-api/4.3" CACHE PATH
    "Folder holding Godot's gdextension_interface.h, 4.3 API (tools/fetch-godot-header.sh)")
if(EXISTS "${STEADYHAND_GODOT_HEADER_DIR}/gdextension_interface.h" AND CMAKE_SIZEOF_VOID_P EQUAL 8)
  set(STEADYHAND_GODOT_HEADER_FOUND ON)
else()
  set(STEADYHAND_GODOT_HEADER_FOUND OFF)
endif()
