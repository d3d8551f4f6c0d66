# The scene: AprilTags placed in the world and the camera that looks at them (intrinsics, distortion),
# loaded from YAML with cv::FileStorage; and the one way any YAML input is opened (yaml_file.hpp:
# libyaml checks the text before OpenCV parses it). Depends on the maths, opencv_core and libyaml.
find_package(OpenCV REQUIRED COMPONENTS core)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBYAML REQUIRED IMPORTED_TARGET yaml-0.1)

add_library(esm_scene
  src/camera_calibration.cpp
  src/scene.cpp
  src/yaml_file.cpp)
target_include_directories(esm_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(esm_scene PUBLIC esm_math opencv_core PRIVATE esm_common PkgConfig::LIBYAML esm_warnings)
add_subdirectory(tag_family)

# The scenes, where data_files.hpp looks for them beside the binaries (configure_file copies again
# whenever a scene changes).
file(GLOB scene_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenes/*.yaml)
foreach(file IN LISTS scene_files)
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${ESM_BUILD_DATA_DIR}/scenes/${name} COPYONLY)
endforeach()
