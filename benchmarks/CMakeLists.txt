add_library(hst_benchmarks
  campaign.cpp
  campaign_runner.cpp
  closed_loop.cpp
  closed_loop_record.cpp
  controller.cpp
  instance_file.cpp
  open_loop.cpp
  problem_set.cpp
  result_json.cpp
  results_store.cpp
  scenario.cpp
)
target_link_libraries(hst_benchmarks PUBLIC hst_solvers hst_plant nlohmann_json::nlohmann_json
                                     Threads::Threads)

# Provenance for the results manifest: the commit and build this binary is.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE HST_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
set_source_files_properties(results_store.cpp PROPERTIES COMPILE_DEFINITIONS
  "HST_GIT_COMMIT=\"${HST_GIT_COMMIT}\";HST_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\"")

add_executable(hstbench main.cpp)
target_link_libraries(hstbench PRIVATE hst_benchmarks hst_reports CLI11::CLI11)

if(HST_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(hst_micro_benchmarks micro_benchmarks.cpp)
  target_link_libraries(hst_micro_benchmarks PRIVATE hst_benchmarks benchmark::benchmark)
  target_compile_definitions(hst_micro_benchmarks PRIVATE HST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_executable(hst_solver_benchmarks solver_benchmarks.cpp)
  target_link_libraries(hst_solver_benchmarks PRIVATE hst_benchmarks benchmark::benchmark)
endif()
