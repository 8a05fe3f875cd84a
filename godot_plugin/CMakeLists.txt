# The Godot 4 addon: the GDExtension library (steadyhand_godot), the generated
# steadyhand.gdextension, and the `godot` install component that assembles the addon folder:
#   cmake --install <build> --component godot --prefix <your Godot project>
# puts everything under <project>/addons/steadyhand/ (use --prefix godot_plugin to fill the
# addon in this repository; its bin/ is gitignored).
#
# The extension is compiled against Godot's official gdextension_interface.h, which
# tools/fetch-godot-header.sh fetches from crates.io (crate gdextension-api) into
# build/godot-api/. CMake never downloads it; without the header the addon is skipped.

include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/SteadyhandGodotHeader.cmake)
if(NOT STEADYHAND_GODOT_HEADER_FOUND)
  message(STATUS "steadyhand: Godot addon skipped: no gdextension_interface.h in "
                 "STEADYHAND_GODOT_HEADER_DIR='${STEADYHAND_GODOT_HEADER_DIR}' (run "
                 "tools/fetch-godot-header.sh, which needs cargo; 64-bit builds only)")
  return()
endif()
message(STATUS "steadyhand: Godot addon against ${STEADYHAND_GODOT_HEADER_DIR}/gdextension_interface.h")

set(SH_GODOT_ADDON_SRC ${CMAKE_CURRENT_SOURCE_DIR}/addons/steadyhand)
set(SH_GODOT_GEN ${CMAKE_CURRENT_BINARY_DIR}/generated)

# Platform folder and file names, as the .gdextension names them.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "aarch64|arm64")
    set(SH_GODOT_PLATFORM linux.arm64)
  else()
    set(SH_GODOT_PLATFORM linux.x86_64)
  endif()
elseif(WIN32)
  set(SH_GODOT_PLATFORM windows.x86_64)
elseif(APPLE)
  set(SH_GODOT_PLATFORM macos)
else()
  set(SH_GODOT_PLATFORM ${CMAKE_SYSTEM_NAME}.${CMAKE_SYSTEM_PROCESSOR})
endif()
if(WIN32)
  set(SH_CORE_SONAME steadyhand.dll)
else()
  set(SH_CORE_SONAME libsteadyhand.so.${PROJECT_VERSION_MAJOR})
endif()

# The class reference, embedded so the editor (4.3+) can load it without file access.
file(READ ${SH_GODOT_ADDON_SRC}/doc_classes/SteadyhandTracker.xml SH_DOC_XML)
configure_file(src/doc_xml.inc.in ${SH_GODOT_GEN}/steadyhand_doc_xml.inc @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${SH_GODOT_ADDON_SRC}/doc_classes/SteadyhandTracker.xml)
# The Linux dependencies: the core library and, with the Yost driver, libserialport.
set(SH_GODOT_LINUX_SERIAL "")
if(STEADYHAND_SERIALPORT_FILE)
  set(SH_GODOT_LINUX_SERIAL ", \"bin/linux.x86_64/libserialport.so\": \"\"")
endif()
configure_file(steadyhand.gdextension.in ${SH_GODOT_GEN}/steadyhand.gdextension @ONLY)

add_library(steadyhand_godot SHARED src/steadyhand_tracker.cpp src/godot_glue.cpp src/godot_xr.cpp)
target_include_directories(steadyhand_godot PRIVATE ${SH_GODOT_GEN})
target_include_directories(steadyhand_godot SYSTEM PRIVATE ${STEADYHAND_GODOT_HEADER_DIR})
target_link_libraries(steadyhand_godot PRIVATE steadyhand::steadyhand)
set_target_properties(steadyhand_godot PROPERTIES
  C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  INSTALL_RPATH "$ORIGIN" BUILD_RPATH "$<TARGET_FILE_DIR:steadyhand>")
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  target_link_options(steadyhand_godot PRIVATE
    "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/exports.map" "LINKER:--no-undefined")
  set_property(TARGET steadyhand_godot APPEND PROPERTY LINK_DEPENDS
               ${CMAKE_CURRENT_SOURCE_DIR}/src/exports.map)
endif()
if(WIN32)
  # steadyhand_godot.dll, as the .gdextension names it; it imports steadyhand.dll beside it.
  set_target_properties(steadyhand_godot PROPERTIES PREFIX "")
endif()
steadyhand_warnings(steadyhand_godot)
steadyhand_self_contained(steadyhand_godot)

# The addon, assembled by the `godot` install component (not part of a plain `cmake --install`).
set(SH_GODOT_DEST addons/steadyhand)
set(SH_GODOT_BIN ${SH_GODOT_DEST}/bin/${SH_GODOT_PLATFORM})
install(DIRECTORY ${SH_GODOT_ADDON_SRC}/ DESTINATION ${SH_GODOT_DEST}
        COMPONENT godot EXCLUDE_FROM_ALL PATTERN "bin" EXCLUDE)
install(FILES ${SH_GODOT_GEN}/steadyhand.gdextension DESTINATION ${SH_GODOT_DEST}
        COMPONENT godot EXCLUDE_FROM_ALL)
install(TARGETS steadyhand_godot
        LIBRARY DESTINATION ${SH_GODOT_BIN} COMPONENT godot EXCLUDE_FROM_ALL
        RUNTIME DESTINATION ${SH_GODOT_BIN} COMPONENT godot EXCLUDE_FROM_ALL)
# The core library next to the extension (found through RPATH $ORIGIN), under its SONAME, and
# libserialport beside it (the core loads it with dlopen from its own folder; THIRDPARTY.md).
install(FILES $<TARGET_FILE:steadyhand> RENAME ${SH_CORE_SONAME} DESTINATION ${SH_GODOT_BIN}
        COMPONENT godot EXCLUDE_FROM_ALL)
steadyhand_install_serialport(${SH_GODOT_BIN} libserialport.so godot EXCLUDE_FROM_ALL)
install(FILES ${PROJECT_SOURCE_DIR}/licenses/LGPL-3.0.txt ${PROJECT_SOURCE_DIR}/licenses/GPL-3.0.txt
              ${PROJECT_SOURCE_DIR}/licenses/libserialport-copyright.txt
              ${PROJECT_SOURCE_DIR}/licenses/MPL-2.0.txt ${PROJECT_SOURCE_DIR}/licenses/godot-MIT.txt
              ${PROJECT_SOURCE_DIR}/licenses/nlohmann-json-copyright.txt
              ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/THIRDPARTY.md
        DESTINATION ${SH_GODOT_DEST}/licenses COMPONENT godot EXCLUDE_FROM_ALL)
