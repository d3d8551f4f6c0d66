# esm-sim: the simulated robot. Integrates the camera pose from the TWIST channel and publishes
# CAMERA_POSE; a real robot's driver replaces it on the same channels.
add_executable(esm-sim main.cpp)
target_compile_definitions(esm-sim PRIVATE ESM_DEFAULT_SCENE="${PROJECT_SOURCE_DIR}/scene/scenes/default.yaml")
target_link_libraries(esm-sim PRIVATE esm_sim esm_scene esm_lcmtypes esm_cli esm_warnings)
set_target_properties(esm-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools)
