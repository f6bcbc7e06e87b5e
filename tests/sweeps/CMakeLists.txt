ctrlsweep_add_test(NAME cli_test SOURCES cli/cli_test.cpp LIBS ctrlsweep_cli LABELS cli)
# The process-level tests run the real binary to check exit codes end to end.
add_dependencies(cli_test ctrlsweep)
target_compile_definitions(cli_test PRIVATE CTRLSWEEP_BINARY="$<TARGET_FILE:ctrlsweep>")

ctrlsweep_add_test(NAME sweep_commands_test SOURCES cli/sweep_commands_test.cpp LABELS cli)
add_dependencies(sweep_commands_test ctrlsweep)
target_compile_definitions(sweep_commands_test PRIVATE CTRLSWEEP_BINARY="$<TARGET_FILE:ctrlsweep>"
                                                       CTRLSWEEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

foreach(name IN ITEMS sweep_spec sweep_runner progress_reporter)
  ctrlsweep_add_test(NAME ${name}_test SOURCES ${name}_test.cpp LIBS ctrlsweep_sweeps LABELS sweeps)
endforeach()

ctrlsweep_add_test(NAME sweep_spec_mutation_test SOURCES sweep_spec_mutation_test.cpp LIBS ctrlsweep_sweeps LABELS sweeps)
target_compile_definitions(sweep_spec_mutation_test PRIVATE CTRLSWEEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
