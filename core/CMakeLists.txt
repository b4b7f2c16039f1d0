add_library(hst_core
  cost.cpp
  ocp.cpp
  parameters.cpp
  text.cpp
  ukf.cpp
)
target_include_directories(hst_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hst_core PUBLIC Eigen3::Eigen)
# The single-precision instantiations must not compute in double behind the
# reader's back: on a float-only FPU that is software emulation.
target_compile_options(hst_core PRIVATE -Wdouble-promotion)
