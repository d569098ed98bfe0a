# app: the fxtruth command line. Verbs wire the libraries together, nothing more.
add_executable(fxtruth
  main.cpp
  verb_scenes.cpp
  verb_gbuffer.cpp
  verb_truth.cpp
)
target_link_libraries(fxtruth PRIVATE fxtruth::groundtruth fxtruth::scenes fxtruth::core
                      CLI11::CLI11 TBB::tbb fxtruth_warnings)
