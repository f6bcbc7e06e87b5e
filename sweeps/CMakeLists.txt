# ctrlsweep_cli: argument parsing, formatting and the commands of the ctrlsweep CLI.
add_library(ctrlsweep_cli
  cli/number_list.cpp
  cli/text_table.cpp
  cli/json_output.cpp
  cli/design_commands.cpp
  cli/analyze_commands.cpp
  cli/exit_codes.cpp
  cli/transient_report.cpp
  cli/disturbance_commands.cpp
)
target_include_directories(ctrlsweep_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ctrlsweep_cli PUBLIC ctrlsweep_engine CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
ctrlsweep_set_warnings(ctrlsweep_cli)

add_executable(ctrlsweep cli/main.cpp)
target_link_libraries(ctrlsweep PRIVATE ctrlsweep_cli)
ctrlsweep_set_warnings(ctrlsweep)
set_target_properties(ctrlsweep PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
