add_library(hst_solvers
  ceres_solver.cpp
  coordinate_newton.cpp
  control_kernel.cpp
  convergence_check.cpp
  coordinate_sweep.cpp
  ipopt_solver.cpp
  nlopt_solver.cpp
  projected_newton/projected_newton.cpp
  registry.cpp
  solver.cpp
)
target_link_libraries(hst_solvers PUBLIC hst_core PRIVATE PkgConfig::Ipopt NLopt::nlopt Ceres::ceres)
target_compile_options(hst_solvers PRIVATE -Wdouble-promotion)
