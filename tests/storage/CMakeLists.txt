foreach(name IN ITEMS schema read_only_query)
  ctrlsweep_add_test(NAME ${name}_test SOURCES ${name}_test.cpp LIBS ctrlsweep_storage LABELS storage)
endforeach()
