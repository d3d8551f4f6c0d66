# The scene: AprilTags placed in the world and the camera that looks at them (intrinsics, distortion),
# loaded from YAML with cv::FileStorage. Depends on the maths and opencv_core only.
find_package(OpenCV REQUIRED COMPONENTS core)

add_library(esm_scene
  src/camera_calibration.cpp
  src/scene.cpp)
target_include_directories(esm_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(esm_scene PUBLIC esm_math PRIVATE opencv_core esm_warnings)
add_subdirectory(tag_family)
