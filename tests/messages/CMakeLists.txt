esm_add_test(test_driver_messages
  SOURCES driver_messages_test.cpp
  LIBS esm_messages
  LABELS unit)
