include(GoogleTest)

function(hst_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE hst_campaign GTest::gmock GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

hst_test(test_core
  core/model_test.cpp
  core/ocp_derivatives_test.cpp
  core/text_test.cpp
  core/shift_test.cpp
  core/ocp_sizes_test.cpp
  core/ocp_update_test.cpp
  core/ukf_test.cpp
)
hst_test(test_solvers
  solvers/coordinate_newton_test.cpp
  solvers/solver_comparison_test.cpp
  solvers/tick_deadline_test.cpp
  solvers/control_kernel_test.cpp
  solvers/back_end_options_test.cpp
  solvers/projected_newton/projected_newton_test.cpp
  solvers/verified_convergence_test.cpp
  solvers/convergence_check_test.cpp
  solvers/single_precision_test.cpp
  solvers/projected_newton/stage_form_test.cpp
  solvers/projected_newton/face_solver_test.cpp
  solvers/projected_newton/active_set_step_test.cpp
  solvers/projected_newton/arc_search_test.cpp
)
target_compile_definitions(test_solvers PRIVATE HST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hst_test(test_plant
  plant/cvode_plant_test.cpp
)
hst_test(test_experiments
  experiments/closed_loop_test.cpp
  experiments/step_optimum_test.cpp
  experiments/table_one_test.cpp
  experiments/tracking_loss_test.cpp
)
target_compile_definitions(test_experiments PRIVATE HST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hst_test(test_config
  config/instance_file_test.cpp
  config/scenario_file_test.cpp
  config/campaign_file_test.cpp
  config/sweep_test.cpp
  config/controller_file_test.cpp
  config/solver_options_file_test.cpp
)
target_compile_definitions(test_config PRIVATE HST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hst_test(test_campaign
  campaign/campaign_runner_test.cpp
  campaign/results_folder_faults_test.cpp
  campaign/robustness_test.cpp
  campaign/task_pool_test.cpp
)
target_compile_definitions(test_campaign PRIVATE HST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hst_test(test_benchmarks
  benchmarks/command_line_test.cpp
)
target_compile_definitions(test_benchmarks PRIVATE
  HSTBENCH_EXECUTABLE="$<TARGET_FILE:hstbench>"
  HST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_benchmarks hstbench)
hst_test(test_allocations solvers/allocation_test.cpp)
hst_test(test_reports reports/report_test.cpp reports/sections_test.cpp
  reports/table_one_report_test.cpp)
target_link_libraries(test_reports PRIVATE hst_reports)
target_compile_definitions(test_reports PRIVATE HST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hst_test(test_results results/verdict_test.cpp results/statistics_test.cpp
  results/metrics_test.cpp results/records_test.cpp)
hst_test(test_architecture architecture_test.cpp)
target_compile_definitions(test_architecture PRIVATE HST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hst_test(test_embedded embedded/target_host_test.cpp embedded/instruction_mix_test.cpp)
target_link_libraries(test_embedded PRIVATE hst_target_runs)
# Processor in the loop: needs both targets' controller firmware, so not a
# ctest test; scripts/embedded.sh builds the firmware and runs it.
add_executable(test_pil embedded/pil_test.cpp)
target_link_libraries(test_pil PRIVATE hst_campaign GTest::gtest_main)
