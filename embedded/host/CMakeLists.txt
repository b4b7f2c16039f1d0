# The host side of the target runs (`hstbench embedded`).
add_library(hst_target_runs target_run.cpp)
target_link_libraries(hst_target_runs PUBLIC hst_config hst_solvers)
