foreach(name IN ITEMS disturbance_profile didf_design dormand_prince simulation exact_periodic_run oscillation_estimate scenarios)
  ctrlsweep_add_test(NAME disturbance_${name}_test SOURCES ${name}_test.cpp
                     LIBS ctrlsweep_engine LABELS disturbance)
endforeach()
