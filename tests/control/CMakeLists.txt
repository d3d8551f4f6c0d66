esm_add_test(test_control
  SOURCES laws_test.cpp visual_servo_test.cpp gain_test.cpp
  LIBS esm_control
  LABELS unit)
# Its own binary: it counts every allocation of the process.
esm_add_test(test_control_allocation
  SOURCES allocation_test.cpp
  LIBS esm_control esm_test_allocation_counter
  LABELS unit)
