# Google Benchmark suites. Build with the release preset and run, e.g.
#   ./build/release/bench/bench_step_response --benchmark_repetitions=5
#   bench_step_response  exact step response + metrics per family and order
#   bench_disturbance    one didf_ex1 run per method and integrator
#   bench_user_models    a user's loop against its preset; controller_design against transient points
#   bench_storage        ResultWriter insert throughput (SQLite)
#   bench_messages       what an MPI run's rank 0 pays to decode each received point
#   bench_sweep          whole sweeps against the thread count; a controller_design point beside a transient one
#   bench_report         the report of the 100k-point cra_100k sweep
set(bench_libs_step_response ctrlsweep_engine)
set(bench_libs_disturbance ctrlsweep_engine)
set(bench_libs_user_models ctrlsweep_engine ctrlsweep_fmt)
set(bench_libs_storage ctrlsweep_storage ctrlsweep_fmt)
set(bench_libs_messages ctrlsweep_sweeps)
set(bench_libs_sweep ctrlsweep_sweeps)
set(bench_libs_report ctrlsweep_reports ctrlsweep_sweeps)
foreach(name IN ITEMS step_response disturbance user_models storage messages sweep report)
  add_executable(bench_${name} bench_${name}.cpp)
  target_link_libraries(bench_${name} PRIVATE ${bench_libs_${name}} benchmark::benchmark)
  target_include_directories(bench_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  ctrlsweep_set_warnings(bench_${name})
endforeach()
target_compile_definitions(bench_report PRIVATE CTRLSWEEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
