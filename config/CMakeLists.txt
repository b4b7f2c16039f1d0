# Every file format: reading (and writing) instances, scenarios, controllers,
# campaigns and problem sets. The only library that sees YAML.
add_library(hst_config
  campaign_file.cpp
  sweep.cpp
  controller_file.cpp
  instance_file.cpp
  problem_set_file.cpp
  scenario_file.cpp
  solver_options_file.cpp
  verdict_rules_file.cpp
  yaml_map.cpp
)
target_link_libraries(hst_config PUBLIC hst_experiments yaml-cpp nlohmann_json::nlohmann_json)
