# libFuzzer targets, one per reader of user input (scripts/fuzz.sh runs them).
# Only with clang: configure with the "fuzz" preset.
foreach(target fuzz_instance_file fuzz_scenario_file fuzz_campaign_file fuzz_results_folder)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE hst_campaign hst_reports)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${target} PRIVATE HST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
