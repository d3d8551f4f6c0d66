# esm-controller, the thin process around esm_controller_loop, and esm-teach, which records desired
# features (teach-by-showing).
add_executable(esm-controller main.cpp)
add_executable(esm-teach teach_main.cpp)
foreach(exe esm-controller esm-teach)
  target_link_libraries(${exe} PRIVATE esm_controller_loop esm_common esm_messages Threads::Threads esm_warnings)
endforeach()
install(TARGETS esm-controller esm-teach RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
