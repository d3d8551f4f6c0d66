esm_add_test(test_controller
  SOURCES laws_test.cpp visual_servo_test.cpp gain_test.cpp
  LIBS esm_controller
  LABELS unit)
# Its own binary: it counts every allocation of the process.
esm_add_test(test_controller_allocation
  SOURCES allocation_test.cpp
  LIBS esm_controller esm_test_allocation_counter
  LABELS unit)
add_subdirectory(loop)
