add_library(hst_core
  cost.cpp
  ocp.cpp
  parameters.cpp
  text.cpp
  ukf.cpp
)
target_include_directories(hst_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hst_core PUBLIC Eigen3::Eigen)
