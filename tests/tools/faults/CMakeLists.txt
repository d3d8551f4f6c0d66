esm_add_test(test_faults
  SOURCES fault_injector_test.cpp
  LIBS esm_faults
  LABELS unit)
