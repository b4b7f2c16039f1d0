# Reports read result files only: this library links no solver or plant code.
add_library(hst_reports
  campaign_section.cpp
  closed_loop_section.cpp
  configuration_section.cpp
  embedded_section.cpp
  target_loop_section.cpp
  failures_section.cpp
  precision_section.cpp
  format.cpp
  open_loop_section.cpp
  gnuplot.cpp
  pdf.cpp
  recommendation_section.cpp
  report.cpp
  report_page.cpp
  results_folder.cpp
  robustness_section.cpp
  run_fields.cpp
  table_one_section.cpp
  timing_section.cpp
  verdict_section.cpp
)
target_include_directories(hst_reports PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hst_reports PUBLIC nlohmann_json::nlohmann_json Boost::headers)
