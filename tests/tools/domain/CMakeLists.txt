esm_add_test(test_domain
  SOURCES wilson_interval_test.cpp domain_study_test.cpp
  LIBS esm_domain
  LABELS unit)
