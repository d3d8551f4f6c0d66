# esm_controller_loop: the controller's logic without LCM's network or clocks (matching by corner key,
# staleness, the state machine, the hand-off between threads), tested in-process. esm-controller is
# the thin process around it; esm-teach records desired features (teach-by-showing).
# No dependency on the simulator or vision: a hardware camera and robot drive it through the channels.
add_library(esm_controller_loop
  src/feature_frame.cpp
  src/desired_features.cpp
  src/controller_config.cpp
  src/controller_core.cpp
  src/loop_statistics.cpp)
target_include_directories(esm_controller_loop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(esm_controller_loop PUBLIC esm_control esm_scene PRIVATE esm_warnings)

add_executable(esm-controller main.cpp)
add_executable(esm-teach teach_main.cpp)
foreach(exe esm-controller esm-teach)
  target_link_libraries(${exe} PRIVATE esm_controller_loop esm_common esm_messages Threads::Threads esm_warnings)
endforeach()
install(TARGETS esm-controller esm-teach RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
