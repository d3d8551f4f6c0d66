# esm-render and esm-detect: the renderer and the vision pipeline from the command line.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

add_executable(esm-render esm_render.cpp)
target_link_libraries(esm-render PRIVATE esm_sim_render esm_scene esm_common esm_messages opencv_imgcodecs esm_warnings)

add_executable(esm-detect esm_detect.cpp)
target_link_libraries(esm-detect PRIVATE esm_vision esm_scene esm_common esm_messages opencv_imgproc opencv_imgcodecs esm_warnings)
install(TARGETS esm-render esm-detect RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
