# esm_experiment: the headless simulator of the paper's experiments (IBVS runs, the toy problem of
# Sec. V, the advance/retreat study of Sec. VI). Eigen and the maths and control libraries only.
add_library(esm_experiment
  src/run_failure.cpp
  src/ibvs_simulation.cpp
  src/toy_problem.cpp
  src/advance_retreat_study.cpp
  src/convergence_order.cpp
  src/convergence_experiment.cpp)
target_include_directories(esm_experiment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(esm_experiment PUBLIC esm_controller esm_math PRIVATE esm_warnings)

# esm-experiment, in build/tools/ where tools/esm looks for it.
add_executable(esm-experiment
  cli/main.cpp
  cli/io.cpp
  cli/camera_run_flags.cpp
  cli/toy_command.cpp
  cli/ibvs_command.cpp
  cli/sweep_command.cpp
  cli/convergence_command.cpp)
target_link_libraries(esm-experiment PRIVATE esm_experiment esm_domain esm_common nlohmann_json::nlohmann_json esm_warnings)
install(TARGETS esm-experiment RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
