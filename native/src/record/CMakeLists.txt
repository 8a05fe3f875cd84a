# Recording format (docs/recording.md): CRC-32C, record encoding, the streaming reader and the
# tracker's recorder (writer thread + bounded queue). Part of the core library.
target_sources(steadyhand_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/crc32c.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/format.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/meta.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/reader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/recorder.cpp
)
