# esm-bench-vision: per-frame cost at 640x480 of the render, of raw AprilTag detection and of the
# whole vision pipeline, on the same frames; and detection's scaling with pixels, tags and threads.
find_package(benchmark REQUIRED)
find_package(apriltag REQUIRED)

add_executable(esm-bench-vision bench_vision.cpp detection_scaling.cpp)
target_link_libraries(esm-bench-vision PRIVATE esm_sim_render esm_vision esm_scene esm_common apriltag::apriltag
  benchmark::benchmark_main esm_warnings)
