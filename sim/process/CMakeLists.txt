# esm-sim: the simulated robot driver (free camera or arm). Runs the command gate on TWIST and
# DRIVER_COMMAND and publishes CAMERA_POSE, JOINT_STATE and DRIVER_STATUS; a real robot's driver
# replaces it on the same channels (docs/drivers.md).
add_executable(esm-sim main.cpp)
target_link_libraries(esm-sim PRIVATE esm_sim esm_sim_arm esm_driver esm_scene esm_common esm_messages esm_warnings)
install(TARGETS esm-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
