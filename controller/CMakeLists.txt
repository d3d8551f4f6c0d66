# esm_control: the control laws and the visual-servo step. Eigen and esm_math only, no I/O.
add_library(esm_control
  src/least_squares_laws.cpp
  src/gain.cpp
  src/visual_servo.cpp)
target_include_directories(esm_control PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(DIRECTORY include/esm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
target_link_libraries(esm_control PUBLIC esm_math PRIVATE esm_warnings)
add_subdirectory(process)
