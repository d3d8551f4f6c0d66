# esm-render and esm-detect: the renderer and the vision pipeline from the command line.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

add_executable(esm-render esm_render.cpp)
target_link_libraries(esm-render PRIVATE esm_render esm_scene esm_cli opencv_imgcodecs esm_warnings)
target_compile_definitions(esm-render PRIVATE ESM_DEFAULT_SCENE="${PROJECT_SOURCE_DIR}/scene/scenes/default.yaml")

add_executable(esm-detect esm_detect.cpp)
target_link_libraries(esm-detect PRIVATE esm_vision esm_scene esm_cli opencv_imgproc opencv_imgcodecs esm_warnings)
target_compile_definitions(esm-detect PRIVATE ESM_DEFAULT_SCENE="${PROJECT_SOURCE_DIR}/scene/scenes/default.yaml")
