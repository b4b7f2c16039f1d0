# The host side of the target runs (`hstbench embedded`).
add_library(hst_target_runs answer_check.cpp cycle_model.cpp exec_log_pipe.cpp instruction_mix.cpp pil_run.cpp program_run.cpp target_instances.cpp target_run.cpp
  target_summary.cpp)
target_link_libraries(hst_target_runs PUBLIC hst_config hst_experiments hst_results hst_solvers)
