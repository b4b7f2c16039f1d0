# The results folder: writers, the store, metrics and the schema.
add_library(hst_results
  folder_lock.cpp
  merge.cpp
  metrics.cpp
  output_path.cpp
  provenance.cpp
  robustness.cpp
  results_store.cpp
  run_records.cpp
  solve_result_json.cpp
)
target_link_libraries(hst_results PUBLIC hst_experiments nlohmann_json::nlohmann_json Boost::headers
                                  PRIVATE PkgConfig::Ipopt NLopt::nlopt)

# Provenance: the commit of the sources (regenerated at every build) and the
# build type this binary is.
set(HST_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_target(hst_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUTPUT=${HST_GENERATED_DIR}/git_commit.hpp -P ${PROJECT_SOURCE_DIR}/cmake/write_git_commit.cmake
  BYPRODUCTS ${HST_GENERATED_DIR}/git_commit.hpp
  COMMENT "Recording the git commit")
add_dependencies(hst_results hst_git_commit)
target_include_directories(hst_results PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
set_source_files_properties(provenance.cpp PROPERTIES COMPILE_DEFINITIONS
  "HST_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\"")
