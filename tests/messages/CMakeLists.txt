esm_add_test(test_messages
  SOURCES safe_decode_test.cpp log_reader_test.cpp controller_messages_test.cpp vision_status_message_test.cpp
    receiver_test.cpp
  LIBS esm_messages
  LABELS unit)
target_include_directories(test_messages PRIVATE ${PROJECT_SOURCE_DIR}/tests/controller/loop)
esm_add_test(test_driver_messages
  SOURCES driver_messages_test.cpp
  LIBS esm_messages
  LABELS unit)
