# esm-fault-proxy: forwards chosen channels from one LCM URL to another with seeded faults (drop,
# duplicate, reorder, delay, flood), for the fault-injection tests (tests/system/fault_*_test.py).
# The decisions are the library esm_faults, tested in-process (tests/tools/faults).
add_library(esm_faults src/fault_injector.cpp)
target_include_directories(esm_faults PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(esm_faults PRIVATE esm_warnings)

add_executable(esm-fault-proxy fault_proxy_main.cpp)
target_link_libraries(esm-fault-proxy PRIVATE esm_faults esm_messages esm_common esm_lcmtypes esm_warnings)
install(TARGETS esm-fault-proxy RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
