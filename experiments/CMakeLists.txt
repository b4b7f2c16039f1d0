# Scenarios, controllers, run types, the closed and open loops, problem sets:
# no file formats and no files.
add_library(hst_experiments
  best_known.cpp
  closed_loop.cpp
  controller.cpp
  open_loop.cpp
  problem_set.cpp
  step_optimum.cpp
  tracking_loss.cpp
)
target_link_libraries(hst_experiments PUBLIC hst_solvers hst_plant nlohmann_json::nlohmann_json)
