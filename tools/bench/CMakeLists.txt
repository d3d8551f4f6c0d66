# esm-bench: Google Benchmark (Debian's libbenchmark-dev) of the control step, in build/tools/ where
# tools/esm looks for it.
find_package(benchmark REQUIRED)

add_executable(esm-bench control_laws_bench.cpp)
target_link_libraries(esm-bench PRIVATE esm_controller benchmark::benchmark esm_warnings)
