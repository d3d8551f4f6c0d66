esm_add_test(test_driver
  SOURCES command_gate_test.cpp twist_rate_limiter_test.cpp
  LIBS esm_driver
  LABELS unit)
# Its own binary: it counts every allocation of the process.
esm_add_test(test_driver_allocation
  SOURCES allocation_test.cpp
  LIBS esm_driver esm_test_allocation_counter
  LABELS unit)

# The driver contract over real LCM (tools/driver/conformance_main.cpp), each on its own udpm port:
# both simulated drivers conform, and a driver that arms itself at start fails that very rule.
set(conformance_tests
  free_camera "$<TARGET_FILE:esm-sim>" 7827 "the driver conforms"
  ur5e "$<TARGET_FILE:esm-sim> --robot ur5e" 7828 "the driver conforms"
  catches_a_driver_armed_at_start "$<TARGET_FILE:esm-sim> --arm" 7829 "FAIL +disarmed start")
while(conformance_tests)
  list(POP_FRONT conformance_tests name driver port expected)
  add_test(NAME conformance.${name} COMMAND esm-conformance --driver "${driver}" --port ${port})
  set_tests_properties(conformance.${name} PROPERTIES LABELS system TIMEOUT 60 PASS_REGULAR_EXPRESSION "${expected}")
endwhile()
