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
