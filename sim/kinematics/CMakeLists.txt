# esm_sim: the simulated camera's motion (twist integration with a watchdog) and the check of what it
# can see. The maths and the scene only: no LCM, so it is tested in-process.
add_library(esm_sim
  src/camera_kinematics.cpp
  src/visibility_monitor.cpp)
target_include_directories(esm_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(esm_sim PUBLIC esm_math esm_scene PRIVATE esm_warnings)
