# esm-vision: the camera process. Renders the scene at the latest CAMERA_POSE (or reads files, a video,
# a live camera, or IMAGE over LCM), detects the tags and publishes FEATURES (and IMAGE on request).
# A hardware camera driver that publishes FEATURES, or IMAGE into `--source lcm`, replaces it.
add_executable(esm-vision main.cpp features_publisher.cpp)
target_compile_definitions(esm-vision PRIVATE ESM_DEFAULT_SCENE="${PROJECT_SOURCE_DIR}/scene/scenes/default.yaml")
target_link_libraries(esm-vision PRIVATE esm_vision esm_render esm_scene esm_lcmtypes esm_cli esm_warnings)
set_target_properties(esm-vision PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools)
