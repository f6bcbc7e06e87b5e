# ctrlsweep_engine: models, numerics, simulation and metrics. Pure: no I/O, no global
# state; depends only on Eigen (and, for the disturbance family, SUNDIALS). fmt is
# used for exception messages only.
add_library(ctrlsweep_engine)
# One folder per room, lowest first; engine/README.md says what each holds and which rooms
# it may include (checked by cmake/ctrlsweep_include_rules.cmake).
target_sources(ctrlsweep_engine PRIVATE
  common/closest_name.cpp
  numerics/polynomial.cpp
  numerics/hessenberg_eigenvalues.cpp
  numerics/real_roots.cpp
  numerics/separated_real_roots.cpp
  numerics/root_polishing.cpp
  numerics/magnitude_squared.cpp
  numerics/significant_digits.cpp
  models/transfer_function.cpp
  models/state_space.cpp
  models/model_expression.cpp
  design/characteristic_ratios.cpp
  design/cdm.cpp
  design/cra.cpp
  design/k_scaling.cpp
  design/pole_placement.cpp
  transient/step_response.cpp
  transient/step_response_signal.cpp
  transient/modal_step_response.cpp
  transient/clustered_step_response.cpp
  transient/signal_track.cpp
  transient/step_metrics.cpp
  transient/frequency_metrics.cpp
  transient/pole_metrics.cpp
  transient/transient_analysis.cpp
  transient/loop_margins.cpp
  controller/output_feedback.cpp
  controller/state_feedback.cpp
  scenario/parameter_schema.cpp
  scenario/number_list.cpp
  scenario/scenario.cpp
  disturbance/disturbance_profile.cpp
  disturbance/feedback_loop.cpp
  disturbance/didf_design.cpp
  disturbance/cancellation_method.cpp
  disturbance/closed_loop_model.cpp
  disturbance/dormand_prince.cpp
  disturbance/simulation.cpp
  disturbance/exact_linear_run.cpp
  disturbance/exact_periodic_run.cpp
  disturbance/scenarios.cpp
  disturbance/oscillation_estimate.cpp
  pendubot/pendubot.cpp
  catalog/target_design.cpp
  catalog/loop_metric_columns.cpp
  catalog/point_model_cache.cpp
  catalog/transient_scenario.cpp
  catalog/controller_design_scenario.cpp
  catalog/pendubot_scenario.cpp
  catalog/disturbance_scenarios.cpp
  catalog/scenario_catalog.cpp
)
# Installed, the headers sit in include/ctrlsweep/engine/<room>: both
# `#include <ctrlsweep/engine/<room>/x.hpp>` and the headers' own "engine/<room>/x.hpp" resolve.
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
        FILES_MATCHING PATTERN "*.hpp" PATTERN "README.md")
