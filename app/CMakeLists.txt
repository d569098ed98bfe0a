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
# Every verb file includes CLI11, whose header-only validators cost each file some 6 s of
# code generation; batches of five pay that twice instead of ten times. The verbs' helpers
# live in one anonymous namespace per batch, so they keep distinct names.
set_target_properties(fxtruth PROPERTIES UNITY_BUILD ${FXTRUTH_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 5)
