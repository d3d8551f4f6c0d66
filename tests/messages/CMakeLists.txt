esm_add_test(test_messages
  SOURCES safe_decode_test.cpp log_reader_test.cpp
  LIBS esm_messages
  LABELS unit)
esm_add_test(test_driver_messages
  SOURCES driver_messages_test.cpp
  LIBS esm_messages
  LABELS unit)
