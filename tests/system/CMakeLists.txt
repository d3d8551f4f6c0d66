# The running system: end-to-end tests (label system) start the real processes over real LCM, each
# on its own multicast port. The simulator's kinematics are tested in-process here too.
esm_add_test(test_sim_kinematics
  SOURCES camera_kinematics_test.cpp
  LIBS esm_sim esm_messages
  LABELS unit)

# End to end: the real processes over real LCM, each test on its own udpm port.
add_executable(esm-log-tamper-config tamper_config.cpp)
target_link_libraries(esm-log-tamper-config PRIVATE esm_lcmtypes esm_warnings)
# A test helper, not a user tool: kept out of bin/.
set_target_properties(esm-log-tamper-config PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(system_tests
  default_scenario_test 7801
  retreat_test 7802
  watchdog_test 7803
  stale_features_test 7804
  verify_log_test 7805
  vision_replay_test 7806
  teach_test 7807)
while(system_tests)
  list(POP_FRONT system_tests name port)
  add_test(NAME system.${name}
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/${name}.py --build ${CMAKE_BINARY_DIR} --port ${port})
  # Four processes each: PROCESSORS 2 keeps `ctest -j2` from overloading a 2-core machine.
  set_tests_properties(system.${name} PROPERTIES LABELS system TIMEOUT 90 PROCESSORS 2
    ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
endwhile()
