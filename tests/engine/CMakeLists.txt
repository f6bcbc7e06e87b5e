set(engine_tests
  polynomial
  hessenberg_eigenvalues
  transfer_function
  state_space
  characteristic_ratios
  cdm
  cra
  k_scaling
  pole_placement
  step_response
  step_metrics
  modal_step_response
  real_roots
  separated_real_roots
  frequency_metrics
  significant_digits
  pendubot
  pole_metrics
  number_list
  parameter_schema
  scenario
  closest_name
)
foreach(name IN LISTS engine_tests)
  ctrlsweep_add_test(NAME ${name}_test SOURCES ${name}_test.cpp LIBS ctrlsweep_engine LABELS engine)
endforeach()
add_subdirectory(disturbance)
