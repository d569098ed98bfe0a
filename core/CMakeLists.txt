# core: the shared vocabulary (images and their files, errors, progress, timing, math types).
add_library(fxtruth_core
  atomic_file.cpp
  error.cpp
  image.cpp
  image_io.cpp
  memory_estimate.cpp
  progress.cpp
  sampling.cpp
  content_hash.cpp
  knob_table.cpp
  file_name.cpp
)
add_library(fxtruth::core ALIAS fxtruth_core)
target_include_directories(fxtruth_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fxtruth_core
  PUBLIC glm::glm fmt::fmt spdlog::spdlog nlohmann_json::nlohmann_json
  PRIVATE OpenImageIO::OpenImageIO fxtruth_warnings)
# The 16-lane sampling loops (sampling.cpp) vectorize only without errno on sqrt.
set_source_files_properties(sampling.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
target_compile_definitions(fxtruth_core PUBLIC GLM_ENABLE_EXPERIMENTAL
                           FXTRUTH_VERSION="${PROJECT_VERSION}")
