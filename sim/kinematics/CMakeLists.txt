# esm_sim: the check of what the simulated camera can see. The maths and the scene only: no LCM, so it
# is tested in-process. (The camera's motion is the command gate's, driver/, and the arm's, sim/arm.)
add_library(esm_sim
  src/visibility_monitor.cpp)
target_include_directories(esm_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(esm_sim PUBLIC esm_math esm_scene PRIVATE esm_warnings)
