# metrics: how wrong a shader's output is against its ground truth. Depends on core only:
# channel names and masks come in as parameters, so it never sees the G-buffer's producers.
add_library(fxtruth_metrics
  channel_set.cpp
  mask.cpp
  pooling.cpp
  separable_filter.cpp
  error_stats.cpp
  ssim.cpp
  color_space.cpp
  flip.cpp
  noise_aware.cpp
  affine_fit.cpp
  ao_decomposition.cpp
  comparison.cpp
)
add_library(fxtruth::metrics ALIAS fxtruth_metrics)
target_link_libraries(fxtruth_metrics
  PUBLIC fxtruth::core
  PRIVATE TBB::tbb fxtruth_warnings)
# The filters' clones (AVX2, AVX-512) must round as the scalar code does: no fused multiply-adds,
# and vectorized at -O2 (whose "very cheap" cost model leaves loops of unknown length scalar).
set_source_files_properties(separable_filter.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-fvect-cost-model=dynamic")
