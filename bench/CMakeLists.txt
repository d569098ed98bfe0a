# Benchmarks (Google Benchmark). Speed targets live here, never in timed tests.
add_executable(fxtruth_bench
  bench_main.cpp
  gbuffer_bench.cpp
  ao_bench.cpp
)
target_link_libraries(fxtruth_bench PRIVATE fxtruth::groundtruth fxtruth::scenes benchmark::benchmark
                      TBB::tbb fxtruth_warnings)
