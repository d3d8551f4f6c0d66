# esm_scene_tag_family: AprilTag's families by name, shared by the renderer and the detector.
add_library(esm_scene_tag_family src/tag_family.cpp)
target_include_directories(esm_scene_tag_family PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(esm_scene_tag_family PUBLIC apriltag::apriltag PRIVATE esm_warnings)
