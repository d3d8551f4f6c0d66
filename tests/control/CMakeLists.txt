esm_add_test(test_control
  SOURCES laws_test.cpp visual_servo_test.cpp gain_test.cpp
  LIBS esm_control
  LABELS unit)
# Its own binary: it replaces the global operator new to count allocations.
esm_add_test(test_control_allocation
  SOURCES allocation_test.cpp
  LIBS esm_control
  LABELS unit)
