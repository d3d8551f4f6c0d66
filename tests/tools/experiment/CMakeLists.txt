esm_add_test(test_paper_claims
  SOURCES paper_claims_test.cpp
  LIBS esm_experiment
  LABELS paper)
# The figures the docs print, pinned (domain study included).
esm_add_test(test_pinned_results
  SOURCES pinned_results_test.cpp
  LIBS esm_experiment esm_domain
  LABELS paper)
esm_add_test(test_experiment
  SOURCES ibvs_simulation_test.cpp
  LIBS esm_experiment
  LABELS unit)
# Its own binary: it counts every allocation of the process.
esm_add_test(test_experiment_allocation
  SOURCES run_allocation_test.cpp
  LIBS esm_experiment esm_test_allocation_counter
  LABELS unit)
esm_add_test(test_experiment_cli
  SOURCES cli_test.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS unit)
target_compile_definitions(test_experiment_cli PRIVATE ESM_EXPERIMENT_BINARY="$<TARGET_FILE:esm-experiment>")
add_dependencies(test_experiment_cli esm-experiment)
