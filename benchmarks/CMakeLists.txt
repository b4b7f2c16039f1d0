# The programs: the hstbench command line and the Google Benchmark programs.
add_executable(hstbench main.cpp)
target_link_libraries(hstbench PRIVATE hst_campaign hst_reports hst_target_runs CLI11::CLI11)
# Where `hstbench embedded` finds the harness the target presets build.
target_compile_definitions(hstbench PRIVATE HST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(HST_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(hst_micro_benchmarks micro_benchmarks.cpp)
  target_link_libraries(hst_micro_benchmarks PRIVATE hst_campaign benchmark::benchmark)
  target_compile_definitions(hst_micro_benchmarks PRIVATE HST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_library(hst_benchmark_cases benchmark_cases.cpp)
  target_link_libraries(hst_benchmark_cases PUBLIC hst_campaign)
  add_executable(hst_solver_benchmarks solver_benchmarks.cpp)
  target_link_libraries(hst_solver_benchmarks PRIVATE hst_benchmark_cases benchmark::benchmark)
  # Instructions per solve under callgrind (valgrind's client requests).
  add_executable(hst_instruction_counts instruction_counts.cpp)
  target_link_libraries(hst_instruction_counts PRIVATE hst_benchmark_cases CLI11::CLI11)
endif()
