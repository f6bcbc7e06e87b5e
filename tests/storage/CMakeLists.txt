foreach(name IN ITEMS database schema read_only_query read_only_query_mutation merge)
  ctrlsweep_add_test(NAME ${name}_test SOURCES ${name}_test.cpp LIBS ctrlsweep_storage LABELS storage)
endforeach()
target_compile_definitions(schema_test PRIVATE CTRLSWEEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
