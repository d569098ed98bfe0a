# Benchmarks (Google Benchmark). Speed targets live here, never in timed tests.
add_executable(fxtruth_bench
  bench_main.cpp
  gbuffer_bench.cpp
  ao_bench.cpp
  mb_bench.cpp
  image_io_bench.cpp
)
target_link_libraries(fxtruth_bench PRIVATE fxtruth::groundtruth fxtruth::scenes benchmark::benchmark
                      TBB::tbb fxtruth_warnings)

# Motion-blur shaders on lavapipe against their C++ twins (effects/).
target_sources(fxtruth_bench PRIVATE effects_bench.cpp)
target_link_libraries(fxtruth_bench PRIVATE fxtruth::effects)

# AO shaders on lavapipe against their C++ twins (effects/ao/).
target_sources(fxtruth_bench PRIVATE ao_effect_bench.cpp)

# The metrics' separable filters (metrics/).
target_sources(fxtruth_bench PRIVATE metrics_bench.cpp)
target_link_libraries(fxtruth_bench PRIVATE fxtruth::metrics)
