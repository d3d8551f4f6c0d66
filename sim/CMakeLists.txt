# The simulated camera. render/ is the OSMesa renderer (esm_render); the kinematics library and the
# esm-sim process go beside it in their own folders.
foreach(dir render kinematics arm process)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
