add_library(hst_benchmarks
  closed_loop.cpp
  instance_file.cpp
  result_json.cpp
)
target_link_libraries(hst_benchmarks PUBLIC hst_solvers hst_plant nlohmann_json::nlohmann_json)

add_executable(hstbench main.cpp)
target_link_libraries(hstbench PRIVATE hst_benchmarks CLI11::CLI11)

if(HST_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(hst_micro_benchmarks micro_benchmarks.cpp)
  target_link_libraries(hst_micro_benchmarks PRIVATE hst_benchmarks benchmark::benchmark)
  add_executable(hst_solver_benchmarks solver_benchmarks.cpp)
  target_link_libraries(hst_solver_benchmarks PRIVATE hst_benchmarks benchmark::benchmark)
endif()
