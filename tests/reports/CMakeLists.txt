foreach(name IN ITEMS text_encoding gnuplot_figure figure_style series_filter)
  ctrlsweep_add_test(NAME ${name}_test SOURCES ${name}_test.cpp LIBS ctrlsweep_reports LABELS reports)
endforeach()
ctrlsweep_add_test(NAME report_writer_test SOURCES report_writer_test.cpp LIBS ctrlsweep_reports ctrlsweep_sweeps
                   LABELS reports)
target_compile_definitions(report_writer_test PRIVATE CTRLSWEEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                      CTRLSWEEP_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
ctrlsweep_add_test(NAME figure_check_test SOURCES figure_check_test.cpp LIBS ctrlsweep_reports ctrlsweep_sweeps
                   LABELS reports)
target_compile_definitions(figure_check_test PRIVATE CTRLSWEEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
