# esm_messages: the one layer between LCM and the libraries. Channel names, the LCM URL, the codec of
# every message (LCM type <-> library value, with the status enums tied to the generated constants),
# safe decoding of untrusted packets and logs, and the receiver and publisher every process uses.
# Below the processes and tools, above the libraries whose values it carries.
add_library(esm_messages
  src/lcm_url.cpp
  src/safe_decode.cpp
  src/log_reader.cpp
  src/features_message.cpp
  src/controller_messages.cpp
  src/camera_pose_message.cpp
  src/image_message.cpp
  src/driver_messages.cpp
  src/vision_status_message.cpp)
target_include_directories(esm_messages PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(esm_messages PUBLIC esm_lcmtypes esm_controller_loop esm_driver esm_common esm_math
  PRIVATE esm_warnings)
