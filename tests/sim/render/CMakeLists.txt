find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d)

# The renderer's lens distortion against OpenCV's model (cv::projectPoints).
esm_add_test(test_render_distortion
  SOURCES distortion_test.cpp
  LIBS esm_render esm_vision esm_scene esm_tag_family apriltag::apriltag-utils opencv_calib3d
  LABELS accuracy)
