# ctrlsweep_engine: models, numerics, simulation and metrics. Pure: no I/O, no global
# state; depends only on Eigen (and, from the disturbance issue on, SUNDIALS). fmt is
# used for exception messages only.
add_library(ctrlsweep_engine
  polynomial.cpp
  hessenberg_eigenvalues.cpp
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
  separated_real_roots.cpp
  signal_track.cpp
  step_metrics.cpp
  frequency_metrics.cpp
  significant_digits.cpp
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
# Installed, the headers sit in include/ctrlsweep/engine: both `#include <ctrlsweep/engine/x.hpp>`
# and the headers' own "engine/x.hpp" resolve.
target_include_directories(ctrlsweep_engine PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ctrlsweep>)
target_link_libraries(ctrlsweep_engine PUBLIC Eigen3::Eigen
  PRIVATE ctrlsweep_fmt ${CTRLSWEEP_SUNDIALS_LIBS})
target_compile_definitions(ctrlsweep_engine PUBLIC EIGEN_MPL2_ONLY)
# Its headers need C++20 (std::span, designated initializers): so does every consumer.
target_compile_features(ctrlsweep_engine PUBLIC cxx_std_20)
ctrlsweep_set_warnings(ctrlsweep_engine)

# The engine library for other projects: find_package(ctrlsweep) gives ctrlsweep::engine
# (see cmake/ctrlsweep_package.cmake). Its private dependencies (fmt header-only, the
# static SUNDIALS modules) travel in the exported link interface.
set_target_properties(ctrlsweep_engine PROPERTIES EXPORT_NAME engine)
install(TARGETS ctrlsweep_engine EXPORT ctrlsweepTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ctrlsweep/engine
        FILES_MATCHING PATTERN "*.hpp")
