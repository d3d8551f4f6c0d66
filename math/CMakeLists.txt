# Pure geometry: SE(3), the pinhole camera, point features and their derivatives. Eigen only, no I/O.
add_library(esm_math
  src/se3.cpp
  src/camera.cpp
  src/point_features.cpp
  src/feature_point.cpp)
target_include_directories(esm_math PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(DIRECTORY include/esm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
target_link_libraries(esm_math PUBLIC Eigen3::Eigen PRIVATE esm_warnings)
