# esm_cli: what every process shares: the flag parser, the LCM URL, the clocks and fixed-rate schedule,
# and clean stops on SIGINT/SIGTERM. The standard library and POSIX only.
add_library(esm_cli
  src/flag_parser.cpp
  src/lcm_url.cpp
  src/process_clock.cpp
  src/stop_signal.cpp)
target_include_directories(esm_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(esm_cli PRIVATE esm_warnings)
