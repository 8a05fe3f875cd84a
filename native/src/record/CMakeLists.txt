# Recording format (docs/recording.md): CRC-32C, record encoding, the streaming reader and the
# tracker's recorder (writer thread + bounded queue). The record layer (steadyhand_record).
target_sources(steadyhand_record PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/crc32c.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/format.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/meta.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/reader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/recording_index.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/recorder.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/recording_tap.cpp
)
