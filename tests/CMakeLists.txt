add_subdirectory(engine)
add_subdirectory(storage)
add_subdirectory(reports)
add_subdirectory(sweeps)
add_subdirectory(install)
add_subdirectory(cmake)

# The README's numbers that a command reproduces (scripts/check_docs.sh), with this build.
add_test(NAME DocsCheck.ReadmeNumbersHold COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_docs.sh $<TARGET_FILE:ctrlsweep>)
set_tests_properties(DocsCheck.ReadmeNumbersHold PROPERTIES LABELS docs TIMEOUT 300)
