# ctrlsweep_engine: models, numerics, simulation and metrics. Pure: no I/O, no global
# state; depends only on Eigen (and, from the disturbance issue on, SUNDIALS). fmt is
# used for exception messages only.
add_library(ctrlsweep_engine
  polynomial.cpp
  transfer_function.cpp
  state_space.cpp
  characteristic_ratios.cpp
  cdm.cpp
  cra.cpp
  k_scaling.cpp
  pole_placement.cpp
  step_response.cpp
  step_response_signal.cpp
  modal_step_response.cpp
  real_roots.cpp
  signal_track.cpp
  step_metrics.cpp
  frequency_metrics.cpp
  pole_metrics.cpp
  pendubot.cpp
  transient_analysis.cpp
  disturbance/disturbance_profile.cpp
  disturbance/feedback_loop.cpp
  disturbance/didf_design.cpp
  disturbance/cancellation_method.cpp
  disturbance/closed_loop_model.cpp
  disturbance/dormand_prince.cpp
  disturbance/simulation.cpp
  disturbance/exact_linear_run.cpp
  disturbance/scenarios.cpp
  disturbance/oscillation_estimate.cpp
  closest_name.cpp
  parameter_schema.cpp
  scenario.cpp
  transient_scenario.cpp
  pendubot_scenario.cpp
  disturbance/sweep_scenarios.cpp
  number_list.cpp
)
target_include_directories(ctrlsweep_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ctrlsweep_engine PUBLIC Eigen3::Eigen
  PRIVATE ctrlsweep_fmt ${CTRLSWEEP_SUNDIALS_LIBS})
target_compile_definitions(ctrlsweep_engine PUBLIC EIGEN_MPL2_ONLY)
ctrlsweep_set_warnings(ctrlsweep_engine)
