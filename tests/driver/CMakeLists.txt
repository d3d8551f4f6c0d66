esm_add_test(test_driver
  SOURCES command_gate_test.cpp twist_rate_limiter_test.cpp
  LIBS esm_driver
  LABELS unit)
# Its own binary: it counts every allocation of the process.
esm_add_test(test_driver_allocation
  SOURCES allocation_test.cpp
  LIBS esm_driver esm_test_allocation_counter
  LABELS unit)
