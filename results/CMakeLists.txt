# The results folder: writers, the store, metrics and the schema.
add_library(hst_results
  metrics.cpp
  results_store.cpp
  run_records.cpp
  solve_result_json.cpp
)
target_link_libraries(hst_results PUBLIC hst_experiments nlohmann_json::nlohmann_json
                                  PRIVATE PkgConfig::Ipopt NLopt::nlopt)

# Provenance for the results manifest: the commit and build this binary is.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE HST_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
set_source_files_properties(results_store.cpp PROPERTIES COMPILE_DEFINITIONS
  "HST_GIT_COMMIT=\"${HST_GIT_COMMIT}\";HST_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\"")
