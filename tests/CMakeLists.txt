# Tests: one GoogleTest executable per module, each test discovered into CTest.
include(GoogleTest)

function(fxtruth_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main fxtruth_warnings)
  target_compile_definitions(${name} PRIVATE FXTRUTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  # One translation unit per batch of test files: GoogleTest, gmock and nlohmann-json are then
  # parsed and instantiated once a batch instead of once a file. Each test file keeps its
  # helpers in a namespace named after it (fxt::image_test, ...), so the files of a batch do
  # not see, or overload, each other's helpers.
  set_target_properties(${name} PROPERTIES UNITY_BUILD ${FXTRUTH_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 8)
endfunction()

fxtruth_test(core_tests
  SOURCES core/image_test.cpp core/image_io_test.cpp core/progress_test.cpp core/sampling_test.cpp
          core/atomic_file_test.cpp core/memory_estimate_test.cpp
  LIBS fxtruth::core GTest::gmock)

fxtruth_test(scenes_tests
  SOURCES scenes/transform_track_test.cpp scenes/gltf_loader_test.cpp scenes/manifest_loader_test.cpp
  LIBS fxtruth::scenes nlohmann_json::nlohmann_json)

fxtruth_test(groundtruth_tests
  SOURCES groundtruth/gbuffer_test.cpp groundtruth/motion_steps_test.cpp
          groundtruth/ao_integrator_test.cpp groundtruth/ao_estimator_test.cpp
          groundtruth/ao_statistics_test.cpp groundtruth/heightfield_ao_test.cpp
          groundtruth/gt_cache_test.cpp groundtruth/surface_test.cpp
          groundtruth/mb_estimator_test.cpp groundtruth/mb_integrator_test.cpp
          groundtruth/mb_truth_test.cpp groundtruth/motion_footprint_test.cpp
          groundtruth/memory_estimate_test.cpp
          groundtruth/truth_key_test.cpp groundtruth/statistics_power_test.cpp
  LIBS fxtruth::groundtruth TBB::tbb GTest::gmock)

fxtruth_test(app_tests
  SOURCES app/cli_test.cpp app/run_test.cpp app/doc_examples_test.cpp app/gate_test.cpp app/store_cli_test.cpp
          app/truth_cli_test.cpp
  LIBS fxtruth::core nlohmann_json::nlohmann_json GTest::gmock)
target_compile_definitions(app_tests PRIVATE FXTRUTH_BINARY="$<TARGET_FILE:fxtruth>")
add_dependencies(app_tests fxtruth)

# effects: the Vulkan runner on lavapipe, the motion-blur passes against their C++ twins, the
# `shade` verb end to end. Vulkan missing is a failure, not a skip.
fxtruth_test(effects_tests
  SOURCES effects/glsl_compiler_test.cpp effects/vulkan_runner_test.cpp
          effects/motion_blur_settings_test.cpp effects/motion_blur_parity_test.cpp
          effects/motion_blur_properties_test.cpp effects/shade_cli_test.cpp
          effects/ao_settings_test.cpp effects/ao_parity_test.cpp effects/ao_properties_test.cpp
          effects/ao_precision_test.cpp effects/ao_shade_cli_test.cpp effects/shader_edit_test.cpp
          effects/knob_table_test.cpp effects/motion_blur_oracle_test.cpp effects/ao_oracle_test.cpp
  LIBS fxtruth::effects fxtruth::groundtruth fxtruth::scenes TBB::tbb GTest::gmock)
target_compile_definitions(effects_tests PRIVATE FXTRUTH_BINARY="$<TARGET_FILE:fxtruth>"
  FXTRUTH_VALIDATION_BY_DEFAULT=$<IF:$<CONFIG:Debug>,1,0>)  # as effects/ builds it
add_dependencies(effects_tests fxtruth)

# metrics: known answers first; the FLIP parity test runs NVIDIA's flip-evaluator from the
# Python venv that tools/bootstrap.sh --tests makes (build/pyenv), and fails when it is missing.
set(FXTRUTH_FLIP_PYTHON "${PROJECT_SOURCE_DIR}/build/pyenv/bin/python" CACHE FILEPATH
    "Python with flip-evaluator 1.7, for the FLIP parity test")
fxtruth_test(pipeline_tests
  SOURCES pipeline/result_table_test.cpp pipeline/sweep_test.cpp pipeline/sweep_plan_test.cpp
          pipeline/sweep_outputs_test.cpp pipeline/tolerances_test.cpp pipeline/row_store_test.cpp
          pipeline/store_test.cpp pipeline/pass_timing_test.cpp
          pipeline/key_coverage_test.cpp
  LIBS fxtruth::pipeline nlohmann_json::nlohmann_json GTest::gmock)
# The tidy-tables check loads a run's tables in pandas (the same venv: tools/bootstrap.sh --tests).
target_compile_definitions(pipeline_tests PRIVATE
  FXTRUTH_PYTHON="${FXTRUTH_FLIP_PYTHON}"
  FXTRUTH_CHECK_TABLES="${CMAKE_CURRENT_SOURCE_DIR}/pipeline/check_tables.py")

fxtruth_test(metrics_tests
  SOURCES metrics/mask_test.cpp metrics/error_stats_test.cpp metrics/ssim_test.cpp
          metrics/flip_test.cpp metrics/flip_parity_test.cpp metrics/noise_aware_test.cpp
          metrics/affine_fit_test.cpp metrics/ao_decomposition_test.cpp
          metrics/comparison_test.cpp metrics/separable_filter_test.cpp
          metrics/noise_aware_power_test.cpp
  LIBS fxtruth::metrics)
target_compile_definitions(metrics_tests PRIVATE
  FXTRUTH_FLIP_PYTHON="${FXTRUTH_FLIP_PYTHON}"
  FXTRUTH_FLIP_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/metrics/run_flip_evaluator.py")

# hardening: untrusted scene input. The bad-input corpus (tests/bad_inputs/) and a sample of the
# manifest fuzzer run the real binary; the fuzzer's mutants also run in-process.
fxtruth_test(hardening_tests
  SOURCES hardening/bad_input_corpus_test.cpp hardening/manifest_fuzz_test.cpp
          hardening/gltf_fuzz_test.cpp hardening/file_name_test.cpp
  LIBS fxtruth::groundtruth fxtruth::scenes nlohmann_json::nlohmann_json GTest::gmock)
target_compile_definitions(hardening_tests PRIVATE FXTRUTH_BINARY="$<TARGET_FILE:fxtruth>")
add_dependencies(hardening_tests fxtruth)

# scaleout: sweeps as shards on one store (docs/scale-out.md): the partition and cost model, N
# shard processes then --assemble against one process, and a real one-node Slurm running a
# 4-task job array (needs root, slurm-wlm and munge; missing is a failure, not a skip).
fxtruth_test(scaleout_tests
  SOURCES scaleout/shard_plan_test.cpp scaleout/shard_cli_test.cpp
  LIBS fxtruth::pipeline GTest::gmock)
target_compile_definitions(scaleout_tests PRIVATE FXTRUTH_BINARY="$<TARGET_FILE:fxtruth>"
  FXTRUTH_COMPARE_TABLES="${CMAKE_CURRENT_SOURCE_DIR}/scaleout/compare_tables.py")
add_dependencies(scaleout_tests fxtruth)
add_test(NAME ScaleOut.SlurmJobArrayEqualsALocalRun
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scaleout/slurm_array_test.sh $<TARGET_FILE:fxtruth> ${PROJECT_SOURCE_DIR})
set_tests_properties(ScaleOut.SlurmJobArrayEqualsALocalRun PROPERTIES TIMEOUT 300)

# report: the library's unit tests, and the report in a real browser (Debian's chromium and
# chromedriver through the system Python's Selenium; either missing is a failure).
fxtruth_test(report_tests
  SOURCES report/report_test.cpp report/report_cli_test.cpp
  LIBS fxtruth::report fxtruth::core nlohmann_json::nlohmann_json GTest::gmock)
target_compile_definitions(report_tests PRIVATE FXTRUTH_BINARY="$<TARGET_FILE:fxtruth>")
add_dependencies(report_tests fxtruth)
set(FXTRUTH_SYSTEM_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python with python3-selenium, for the report's browser test")
add_test(NAME report.browser
         COMMAND ${FXTRUTH_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/report/report_browser_test.py
                 $<TARGET_FILE:fxtruth> ${PROJECT_SOURCE_DIR})
set_tests_properties(report.browser PROPERTIES TIMEOUT 600)

# stability (issue 15): closed-form precision of the production formats, the stress scene
# families, the stability columns, the breaking-point summary and the gate's non-finite rule.
fxtruth_test(stability_tests
  SOURCES effects/format_precision_test.cpp scenes/stress_scene_test.cpp pipeline/stability_summary_test.cpp
          groundtruth/stress_truth_test.cpp pipeline/stress_sweep_test.cpp
  LIBS fxtruth::pipeline GTest::gmock)
target_compile_definitions(stability_tests PRIVATE FXTRUTH_BINARY="$<TARGET_FILE:fxtruth>")
add_dependencies(stability_tests fxtruth)
