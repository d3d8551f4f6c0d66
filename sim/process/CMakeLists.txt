# esm-sim: the simulated robot. Integrates the camera pose from the TWIST channel and publishes
# CAMERA_POSE; a real robot's driver replaces it on the same channels.
add_executable(esm-sim main.cpp)
target_link_libraries(esm-sim PRIVATE esm_sim esm_scene esm_common esm_messages esm_warnings)
install(TARGETS esm-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
