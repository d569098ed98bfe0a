# pipeline: runs are plans. From scenes and requested settings it derives the jobs (G-buffers,
# ground truth, shader runs, comparisons), reuses the store, runs the rest, and writes tidy
# results. On top of groundtruth, effects and metrics; app's verbs call it.
add_library(fxtruth_pipeline
  result_table.cpp
  setting_grid.cpp
  mb_knobs.cpp
  ao_knobs.cpp
  sweep_spec.cpp
  row_store.cpp
  versions.cpp
  plan_filter.cpp
  tolerances.cpp
  row_keys.cpp
  row_columns.cpp
  sweep_session.cpp
  sweep_plan.cpp
  cost_model.cpp
  shard_plan.cpp
  effect_rows.cpp
  sweep_outputs.cpp
  sweep_runner.cpp
  baseline.cpp
  heatmap_png.cpp
  gate.cpp
  gate_reports.cpp
  stress_axes.cpp
  stability_columns.cpp
  stability_summary.cpp
)
add_library(fxtruth::pipeline ALIAS fxtruth_pipeline)
target_link_libraries(fxtruth_pipeline
  PUBLIC fxtruth::groundtruth fxtruth::effects fxtruth::metrics fxtruth::scenes fxtruth::core
         nlohmann_json::nlohmann_json
  PRIVATE TBB::tbb fxtruth_warnings)
