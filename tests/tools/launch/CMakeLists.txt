# tools/launch: the scripts that start and measure the running system, on made-up runs (no processes).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME tools.launch.timing_report_test COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/timing_report_test.py)
set_tests_properties(tools.launch.timing_report_test PROPERTIES LABELS unit TIMEOUT 60 ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
