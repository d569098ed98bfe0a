# scenes: the scene model and its loaders (manifest JSON, glTF, procedural shapes, motion), and
# the built-in scene library (library/*.scene.json with their assets).
add_library(fxtruth_scenes
  transform_track.cpp
  scene.cpp
  node_origin.cpp
  mesh_validation.cpp
  gltf_loader.cpp
  json_fields.cpp
  manifest_loader.cpp
  procedural_shapes.cpp
  scene_library.cpp
  scene_hash.cpp
  asset_path.cpp
  scene_limits.cpp
  stress_scene.cpp
)
add_library(fxtruth::scenes ALIAS fxtruth_scenes)
target_link_libraries(fxtruth_scenes
  PUBLIC fxtruth::core
  PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json fxtruth_warnings)
target_compile_definitions(fxtruth_scenes PRIVATE
  FXTRUTH_BUILTIN_SCENE_DIR="${FXTRUTH_BUILTIN_SCENE_DIR}")
