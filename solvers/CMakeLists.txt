add_library(hst_solvers
  coordinate_newton.cpp
  coordinate_sweep.cpp
  registry.cpp
  solver.cpp
  yaml_map.cpp
)
target_link_libraries(hst_solvers PUBLIC hst_core yaml-cpp)
