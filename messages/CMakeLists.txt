# esm_messages: the one layer between LCM and the libraries: channel names, the LCM URL, and the codec
# of every message.
add_library(esm_messages
  src/driver_messages.cpp
  src/lcm_url.cpp)
target_include_directories(esm_messages PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(esm_messages PUBLIC esm_lcmtypes esm_driver PRIVATE esm_warnings)
