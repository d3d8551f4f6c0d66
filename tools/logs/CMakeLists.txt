# The shared process helpers live beside the tools; tools/CMakeLists.txt's list does not name them yet.
if(NOT TARGET esm_cli)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../cli ${CMAKE_BINARY_DIR}/tools/cli)
endif()
