# Google Benchmark suites. Build with the release preset and run, e.g.
#   ./build/release/bench/bench_step_response --benchmark_repetitions=5
add_executable(bench_step_response bench_step_response.cpp)
target_link_libraries(bench_step_response PRIVATE ctrlsweep_engine benchmark::benchmark)
ctrlsweep_set_warnings(bench_step_response)

add_executable(bench_disturbance bench_disturbance.cpp)
target_link_libraries(bench_disturbance PRIVATE ctrlsweep_engine benchmark::benchmark)
ctrlsweep_set_warnings(bench_disturbance)

add_executable(bench_storage bench_storage.cpp)
target_link_libraries(bench_storage PRIVATE ctrlsweep_storage benchmark::benchmark)
ctrlsweep_set_warnings(bench_storage)
