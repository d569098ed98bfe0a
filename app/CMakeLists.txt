# app: the fxtruth command line. Verbs wire the libraries together, nothing more.
add_executable(fxtruth
  main.cpp
  verb_scenes.cpp
  verb_gbuffer.cpp
  verb_shade.cpp
  verb_shade_ao.cpp
  verb_truth.cpp
  verb_truth_mb.cpp
  verb_sweep.cpp
  verb_gate.cpp
  verb_report.cpp
)
target_link_libraries(fxtruth PRIVATE fxtruth::report fxtruth::pipeline fxtruth::effects fxtruth::groundtruth fxtruth::scenes fxtruth::core
                      CLI11::CLI11 TBB::tbb fxtruth_warnings)
