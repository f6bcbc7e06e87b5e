# One folder per engine room, as in engine/; each test is named after the file it tests.
function(ctrlsweep_add_room_tests room)
  foreach(name IN LISTS ARGN)
    ctrlsweep_add_test(NAME ${name}_test SOURCES ${room}/${name}_test.cpp LIBS ctrlsweep_engine LABELS engine ${room})
  endforeach()
endfunction()

ctrlsweep_add_room_tests(common closest_name)
ctrlsweep_add_room_tests(numerics polynomial hessenberg_eigenvalues real_roots separated_real_roots root_polishing magnitude_squared
                         significant_digits)
ctrlsweep_add_room_tests(models transfer_function state_space model_expression)
ctrlsweep_add_room_tests(design characteristic_ratios cdm cra k_scaling pole_placement)
ctrlsweep_add_room_tests(transient step_response step_metrics modal_step_response exact_step_metrics frequency_metrics
                         pole_metrics loop_margins)
ctrlsweep_add_room_tests(controller output_feedback state_feedback)
ctrlsweep_add_room_tests(scenario number_list parameter_schema)
ctrlsweep_add_room_tests(pendubot pendubot)
ctrlsweep_add_room_tests(catalog scenario_catalog controller_design_scenario loop_scenario point_model_cache)
add_subdirectory(disturbance)
