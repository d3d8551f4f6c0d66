# Command-line tools. Each folder is one tool (or a family of them) and owns its CMakeLists.txt.
foreach(dir experiment domain bench bench-vision vision calibrate logs view video driver faults)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
