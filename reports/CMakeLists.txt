# ctrlsweep_reports: reports (HTML, Markdown, CSV, gnuplot figures, findings) from a
# results database alone. Uses storage/ and engine/.
add_library(ctrlsweep_reports
  text_encoding.cpp
  output_file.cpp
  figure_style.cpp
  report_folder.cpp
  gnuplot_figure.cpp
  report_data.cpp
  series_filter.cpp
  sweep_figures.cpp
  design_figures.cpp
  paper_references.cpp
  findings.cpp
  report_writer.cpp
  figure_check.cpp
)
target_include_directories(ctrlsweep_reports PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ctrlsweep_reports PUBLIC ctrlsweep_storage nlohmann_json::nlohmann_json PRIVATE ctrlsweep_fmt)
ctrlsweep_set_warnings(ctrlsweep_reports)
