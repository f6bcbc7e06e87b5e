# ctrlsweep_storage: the SQLite results database (schema, migrations, writer, queries).
# Uses engine/ for the scenario families' result columns; nothing in engine/ uses it.
add_library(ctrlsweep_storage
  database.cpp
  sweep_name.cpp
  schema.cpp
  sweep_store.cpp
  result_writer.cpp
  read_only_query.cpp
  merge.cpp
  point_reuse.cpp
)
target_include_directories(ctrlsweep_storage PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ctrlsweep_storage PUBLIC ctrlsweep_engine ctrlsweep_sqlite3 Threads::Threads PRIVATE ctrlsweep_fmt)
ctrlsweep_set_warnings(ctrlsweep_storage)
