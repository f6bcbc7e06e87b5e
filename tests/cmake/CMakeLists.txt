# The include rules (cmake/ctrlsweep_include_rules.cmake): the project's tree keeps them,
# and the check itself rejects every kind of include that breaks one.
add_test(NAME include_rules_hold
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/ctrlsweep_include_rules.cmake)
add_test(NAME include_rules_catch_wrong_includes
         COMMAND ${CMAKE_COMMAND} -DCHECKER=${PROJECT_SOURCE_DIR}/cmake/ctrlsweep_include_rules.cmake
                 -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/include_rules_scratch -P ${CMAKE_CURRENT_SOURCE_DIR}/include_rules_test.cmake)
set_tests_properties(include_rules_hold include_rules_catch_wrong_includes PROPERTIES LABELS layering)
