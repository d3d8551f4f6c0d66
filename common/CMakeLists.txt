# esm_common: what every process shares, below everything else: the flag parser, the clocks and the
# fixed-rate schedule, clean stops on SIGINT/SIGTERM, the lock-free latest-value hand-off, the
# bounded reading of input files, and the evidence of two senders on one stream (second_sender.hpp).
# The standard library and POSIX only.
add_library(esm_common
  src/flag_parser.cpp
  src/process_clock.cpp
  src/stop_signal.cpp
  src/data_files.cpp
  src/rate_limited_log.cpp
  src/second_sender.cpp
  src/csv_writer.cpp
  src/text_file.cpp
  src/process_main.cpp)
target_include_directories(esm_common PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(esm_common PRIVATE CLI11::CLI11 esm_warnings)
