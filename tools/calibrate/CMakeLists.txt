# esm-calibrate, esm-calibration-target and esm-handeye: calibration from the command line
# (docs/calibration.md).
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)

add_executable(esm-calibrate esm_calibrate.cpp)
target_link_libraries(esm-calibrate PRIVATE esm_vision_calibration esm_vision esm_common opencv_imgcodecs esm_warnings)

add_executable(esm-calibration-target esm_calibration_target.cpp)
target_link_libraries(esm-calibration-target PRIVATE esm_vision_calibration esm_common opencv_imgcodecs esm_warnings)

add_executable(esm-handeye esm_handeye.cpp log_collect.cpp)
target_link_libraries(esm-handeye PRIVATE esm_vision_calibration esm_vision esm_messages esm_common esm_warnings)
install(TARGETS esm-calibrate esm-calibration-target esm-handeye RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
