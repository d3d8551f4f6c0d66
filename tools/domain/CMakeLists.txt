# esm_domain: the Monte Carlo convergence-domain study (esm-experiment domain).
add_library(esm_domain
  src/wilson_interval.cpp
  src/domain_study.cpp
  src/domain_command.cpp)
target_include_directories(esm_domain PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(esm_domain PUBLIC esm_experiment Threads::Threads PRIVATE esm_common esm_warnings)
