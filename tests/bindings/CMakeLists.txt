# Engine-binding tests: each engine's folder decides what it can run here.
foreach(part csharp godot)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
