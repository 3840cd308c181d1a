# The table generators of docs/numerics.md and docs/accuracy.md have quick CTest smoke runs, so
# they are built with the tests too; the rest (Google Benchmark, the Table 1 grid, the fit table)
# only with -DBUILD_BENCHMARKS=ON (docs/testing.md, "Benchmark programs").

# Writes the preset and convergence tables of docs/numerics.md; --quick is its CTest smoke run.
add_executable(numerics_tables numerics_tables.cc)
target_link_libraries(numerics_tables PRIVATE capfit::forward)

# Writes the preset accuracy and cost table of docs/accuracy.md; --quick is its CTest smoke run.
add_executable(capsule_accuracy capsule_accuracy.cc)
target_link_libraries(capsule_accuracy PRIVATE capfit::forward)

# Solves a sample of points by the three paths (sphere, sweep, fit) and compares the verdicts
# (docs/accuracy.md); --quick is its CTest smoke run.
add_executable(verdict_paths verdict_paths.cc)
target_link_libraries(verdict_paths PRIVATE capfit::forward)

# Follows a steady shape as the bending modulus is lowered at a fixed eps (docs/model.md, "Known
# limitations"); --quick is its CTest smoke run.
add_executable(bending_path bending_path.cc)
target_link_libraries(bending_path PRIVATE capfit::forward)

if(BUILD_TESTING)
  add_test(NAME numerics_tables_smoke COMMAND numerics_tables --quick)
  add_test(NAME capsule_accuracy_smoke COMMAND capsule_accuracy --quick)
  add_test(NAME verdict_paths_smoke COMMAND verdict_paths --quick --jobs 1)
  add_test(NAME bending_path_smoke COMMAND bending_path --quick)
  capfit_label_tests(LABELS solver TESTS numerics_tables_smoke capsule_accuracy_smoke
                     verdict_paths_smoke bending_path_smoke)
  capfit_tier_target(solver numerics_tables)
  capfit_tier_target(solver capsule_accuracy)
  capfit_tier_target(solver verdict_paths)
  capfit_tier_target(solver bending_path)
  capfit_check_test_labels()
endif()

if(BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bim_benchmark bim_benchmark.cc)
  target_link_libraries(bim_benchmark PRIVATE capfit::forward benchmark::benchmark
                                              benchmark::benchmark_main)

  # The paper's table 1 grid of critical capillary numbers (docs/accuracy.md).
  add_executable(critical_table critical_table.cc)
  target_link_libraries(critical_table PRIVATE capfit::forward)

  # The fit's accuracy and cost on data/examples (docs/results.md).
  add_executable(fit_table fit_table.cc)
  target_link_libraries(fit_table PRIVATE capfit::inverse capfit::data)
  target_compile_definitions(fit_table PRIVATE
                             CAPFIT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/data/examples")
endif()
