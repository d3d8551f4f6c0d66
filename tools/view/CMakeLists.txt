# esm-render-poses: the scene's camera images for a stream of poses, for tools/view/view.py when a
# log holds no images. The viewer itself is Python (Rerun's SDK); see docs/viewer.md.
find_package(OpenCV REQUIRED COMPONENTS core)
add_executable(esm-render-poses render_poses_main.cpp)
target_link_libraries(esm-render-poses PRIVATE esm_sim_render esm_scene esm_common opencv_core esm_warnings)
install(TARGETS esm-render-poses RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
