#include "scenes/manifest_loader.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

#include "core/error.h"
#include "scenes/gltf_loader.h"
#include "scenes/json_fields.h"
#include "scenes/mesh_validation.h"
#include "scenes/procedural_shapes.h"
#include "scenes/scene_limits.h"

namespace fxt {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kMaxResolution = 16384;
constexpr double kMaxExtent = limits::kMaxWorldCoordinate;  // meters, sizes of shapes

std::string indexed(const std::string& where, std::size_t i) {
  return where + "[" + std::to_string(i) + "]";
}

double positive(JsonFields& f, const std::string& key, double fallback, double upper = kMaxExtent) {
  const double v = f.number(key, fallback);
  if (!(v > 0.0) || v > upper) throw makeError("{}: {} is out of range (0, {}]", f.at(key), v, upper);
  return v;
}

dvec3 unitColor(JsonFields& f, const std::string& key, dvec3 fallback) {
  const dvec3 c = f.vector3(key, fallback);
  for (int i = 0; i < 3; ++i) {
    if (c[i] < 0.0 || c[i] > 1.0) {
      throw makeError("{}: component {} = {} is outside [0, 1] (linear RGB)", f.at(key), i, c[i]);
    }
  }
  return c;
}

dquat eulerXyzDegrees(const dvec3& deg) {
  // Rotate about x first, then y, then z: R = Rz * Ry * Rx.
  const dvec3 r = glm::radians(deg);
  return glm::angleAxis(r.z, dvec3(0, 0, 1)) * glm::angleAxis(r.y, dvec3(0, 1, 0)) *
         glm::angleAxis(r.x, dvec3(1, 0, 0));
}

std::optional<dquat> readRotation(JsonFields& f) {
  if (f.has("rotation_deg") && f.has("rotation_quat")) {
    throw makeError("{}: give either rotation_deg or rotation_quat, not both", f.at("rotation_deg"));
  }
  if (f.has("rotation_deg")) {
    const dvec3 deg = f.vector3("rotation_deg");
    limits::checkDegrees(deg, f.at("rotation_deg"));
    return eulerXyzDegrees(deg);
  }
  if (f.has("rotation_quat")) {
    auto q = f.numbers("rotation_quat");
    if (q.size() != 4) throw makeError("{}: expected [x, y, z, w]", f.at("rotation_quat"));
    const dquat r(q[3], q[0], q[1], q[2]);
    limits::checkQuaternion(r, f.at("rotation_quat"));
    return glm::normalize(r);
  }
  return std::nullopt;
}

std::optional<dvec3> readScale(JsonFields& f) {
  if (!f.has("scale")) return std::nullopt;
  const json& v = *f.value("scale");
  dvec3 s = v.is_number() ? dvec3(f.number("scale")) : f.vector3("scale");
  limits::checkScale(s, f.at("scale"));
  return s;
}

Trs readTransform(const json* v, const std::string& where) {
  Trs trs;
  if (!v) return trs;
  JsonFields f(*v, where);
  trs.translation = f.vector3("translation", dvec3(0.0));
  limits::checkTranslation(trs.translation, limits::kMaxWorldCoordinate, f.at("translation"));
  if (auto r = readRotation(f)) trs.rotation = *r;
  if (auto s = readScale(f)) trs.scale = *s;
  f.rejectUnknown();
  return trs;
}

void readKeyframes(const json& v, const std::string& where, TransformTrack& track) {
  JsonFields f(v, where);
  const std::string interp = f.string("interpolation", "linear");
  Interpolation mode;
  if (interp == "linear") {
    mode = Interpolation::Linear;
  } else if (interp == "step") {
    mode = Interpolation::Step;
  } else {
    throw makeError("{}: unknown interpolation '{}' (linear or step)", f.at("interpolation"), interp);
  }
  track.translationKeys.interpolation = track.rotationKeys.interpolation =
      track.scaleKeys.interpolation = mode;
  const json* keys = f.value("keys", true);
  if (!keys->is_array() || keys->empty()) {
    throw makeError("{}: expected a non-empty array of keys", f.at("keys"));
  }
  for (std::size_t i = 0; i < keys->size(); ++i) {
    JsonFields k((*keys)[i], indexed(f.at("keys"), i));
    const double t = k.number("t");
    if (!(std::abs(t) <= limits::kMaxFrameTime)) {
      throw makeError("{}: {} frames is beyond |t| <= {}", k.at("t"), t, limits::kMaxFrameTime);
    }
    auto push = [&](auto& channel, auto value, const char* name) {
      if (!channel.times.empty() && !(t > channel.times.back())) {
        throw makeError("{}: key times for '{}' must increase ({} after {})", k.at("t"), name, t,
                        channel.times.back());
      }
      channel.times.push_back(t);
      channel.values.push_back(value);
    };
    if (k.has("translation")) {
      const dvec3 p = k.vector3("translation");
      limits::checkTranslation(p, limits::kMaxWorldCoordinate, k.at("translation"));
      push(track.translationKeys, p, "translation");
    }
    if (auto r = readRotation(k)) push(track.rotationKeys, *r, "rotation");
    if (auto s = readScale(k)) push(track.scaleKeys, *s, "scale");
    k.rejectUnknown();
  }
  f.rejectUnknown();
}

void readMotion(const json* v, const std::string& where, TransformTrack& track) {
  if (!v) return;
  JsonFields f(*v, where);
  track.linearVelocity = f.vector3("linear_velocity", dvec3(0.0));
  limits::checkVelocity(track.linearVelocity, f.at("linear_velocity"));
  const dvec3 spin = f.vector3("angular_velocity_deg", dvec3(0.0));
  limits::checkDegrees(spin, f.at("angular_velocity_deg"));
  track.angularVelocity = glm::radians(spin);
  if (const json* k = f.value("keyframes")) readKeyframes(*k, f.at("keyframes"), track);
  f.rejectUnknown();
}

DegenerateTriangles readDegeneratePolicy(JsonFields& f) {
  const std::string s = f.string("degenerate_triangles", "error");
  if (s == "error") return DegenerateTriangles::Error;
  if (s == "drop") return DegenerateTriangles::Drop;
  throw makeError("{}: unknown policy '{}' (error or drop)", f.at("degenerate_triangles"), s);
}

int addMaterial(Scene& scene, const json* v, const std::string& where, const std::string& name) {
  Material material;
  material.name = name;
  if (v) {
    JsonFields f(*v, where);
    material.baseColorFactor = vec3(unitColor(f, "base_color", dvec3(0.8)));
    if (const json* c = f.value("checker")) {
      JsonFields cf(*c, f.at("checker"));
      const int squares = cf.integer("squares", 8);
      if (squares < 1 || squares > 256) {
        throw makeError("{}: {} is out of range 1..256", cf.at("squares"), squares);
      }
      const vec3 other(unitColor(cf, "color", dvec3(0.1)));
      cf.rejectUnknown();
      // The texture multiplies the factor (glTF semantics): squares alternate factor and `color`.
      const vec3 a(1.0f);
      const vec3 b = other / glm::max(material.baseColorFactor, vec3(1e-6f));
      scene.textures.push_back(makeCheckerTexture(a, glm::min(b, vec3(1e6f)), squares));
      material.baseColorTexture = static_cast<int>(scene.textures.size()) - 1;
    }
    f.rejectUnknown();
  }
  scene.materials.push_back(material);
  return static_cast<int>(scene.materials.size()) - 1;
}

Mesh makeShape(JsonFields& f, const std::string& shape) {
  if (shape == "plane") {
    const dvec2 s = f.vector2("size", dvec2(10.0));
    if (!(s.x > 0 && s.y > 0 && s.x <= kMaxExtent && s.y <= kMaxExtent))
      throw makeError("{}: sides must be in (0, {}]", f.at("size"), kMaxExtent);
    return makePlane(s);
  }
  if (shape == "quad") {
    const dvec2 s = f.vector2("size", dvec2(1.0));
    if (!(s.x > 0 && s.y > 0 && s.x <= kMaxExtent && s.y <= kMaxExtent))
      throw makeError("{}: sides must be in (0, {}]", f.at("size"), kMaxExtent);
    return makeQuad(s);
  }
  if (shape == "box") {
    const dvec3 s = f.vector3("size", dvec3(1.0));
    if (!(s.x > 0 && s.y > 0 && s.z > 0 && glm::max(s.x, glm::max(s.y, s.z)) <= kMaxExtent))
      throw makeError("{}: edges must be in (0, {}]", f.at("size"), kMaxExtent);
    return makeBox(s);
  }
  if (shape == "sphere") {
    const double r = positive(f, "radius", 0.5);
    const int segments = f.integer("segments", 48);
    if (segments < 3 || segments > 4096)
      throw makeError("{}: {} is out of range 3..4096", f.at("segments"), segments);
    return makeSphere(r, segments);
  }
  throw makeError("{}: unknown shape '{}' (plane, quad, box, sphere)", f.at("shape"), shape);
}

void readObject(Scene& scene, const json& v, const std::string& where, std::size_t index,
                const fs::path& file, const SceneLoadOptions& options) {
  JsonFields f(v, where);
  const bool isShape = f.has("shape");
  const bool isGltf = f.has("gltf");
  if (isShape == isGltf) throw makeError("{}: give exactly one of 'shape' or 'gltf'", where);

  Node node;
  node.name = f.string("name", isShape ? fmt::format("{}#{}", f.string("shape"), index)
                                       : fmt::format("gltf#{}", index));
  limits::checkName(node.name, f.at("name"));
  node.track.rest = readTransform(f.value("transform"), f.at("transform"));
  node.track.referenceTime = scene.shutter.center;
  readMotion(f.value("motion"), f.at("motion"), node.track);
  const DegenerateTriangles policy = readDegeneratePolicy(f);
  const std::string name = node.name;
  const int nodeIndex = scene.addNode(std::move(node));

  if (isShape) {
    Mesh mesh = makeShape(f, f.string("shape"));
    mesh.name = name;
    mesh.material = addMaterial(scene, f.value("material"), f.at("material"), name);
    validateMesh(mesh, where, policy);
    scene.meshes.push_back(std::move(mesh));
    scene.instances.push_back({name, static_cast<int>(scene.meshes.size()) - 1, nodeIndex});
  } else {
    GltfImportOptions gltf;
    gltf.degenerateTriangles = policy;
    gltf.animation = f.integer("animation", 0);
    gltf.animationStartSeconds = f.number("animation_start_seconds", 0.0);
    if (!(std::abs(gltf.animationStartSeconds) <= limits::kMaxSeconds)) {
      throw makeError("{}: {} s is beyond |t| <= {} s", f.at("animation_start_seconds"),
                      gltf.animationStartSeconds, limits::kMaxSeconds);
    }
    // The scene's folder is the manifest's: the glTF's own buffers and images stay inside it too.
    gltf.assetFolder = fs::absolute(file).parent_path();
    gltf.allowOutsideAssets = options.allowOutsideAssets;
    const fs::path path =
        confinedAsset(gltf.assetFolder, f.string("gltf"), f.at("gltf"), options);
    importGltf(scene, path, nodeIndex, gltf);
  }
  f.rejectUnknown();
}

void readCamera(Scene& scene, const json& v, const std::string& where) {
  JsonFields f(v, where);
  Camera& cam = scene.camera;
  cam.fovYDegrees = f.number("fov_y_deg", 50.0);
  if (!(cam.fovYDegrees > 0.1 && cam.fovYDegrees < 179.0)) {
    throw makeError("{}: {} is out of range (0.1, 179)", f.at("fov_y_deg"), cam.fovYDegrees);
  }
  cam.nearPlane = positive(f, "near", 0.05);
  if (cam.nearPlane < limits::kMinNear) {
    throw makeError("{}: {} is below the smallest near plane {} m", f.at("near"), cam.nearPlane,
                    limits::kMinNear);
  }
  cam.farPlane = positive(f, "far", 1000.0, limits::kMaxFar);
  if (!(cam.farPlane > cam.nearPlane)) {
    throw makeError("{}: far {} must be beyond near {}", f.at("far"), cam.farPlane, cam.nearPlane);
  }
  const dvec3 position = f.vector3("position");
  const dvec3 target = f.vector3("look_at");
  const dvec3 up = f.vector3("up", dvec3(0, 1, 0));
  limits::checkTranslation(position, limits::kMaxWorldCoordinate, f.at("position"));
  limits::checkTranslation(target, limits::kMaxWorldCoordinate, f.at("look_at"));
  limits::checkTranslation(up, 1e6, f.at("up"));
  const dvec3 forward = target - position;
  if (glm::length(forward) < 1e-9 * (1.0 + glm::length(position))) {
    throw makeError("{}: look_at equals position", f.at("look_at"));
  }
  const dvec3 fwd = glm::normalize(forward);
  const dvec3 right = glm::cross(fwd, up);
  if (glm::length(right) < 1e-9) throw makeError("{}: up is parallel to the view direction", f.at("up"));
  const dvec3 r = glm::normalize(right);
  const glm::dmat3 basis(r, glm::cross(r, fwd), -fwd);  // columns: camera x, y, z in world
  Node node;
  node.name = "camera";
  node.track.rest.translation = position;
  node.track.rest.rotation = glm::normalize(glm::quat_cast(basis));
  node.track.referenceTime = scene.shutter.center;
  readMotion(f.value("motion"), f.at("motion"), node.track);
  f.rejectUnknown();
  cam.node = scene.addNode(std::move(node));
}

void readEffects(Scene& scene, const json& v, const std::string& where) {
  auto request = [&](const std::string& name, const json* defaults, const std::string& at) {
    if (name == "ao") {
      scene.effects.ambientOcclusion = true;
      if (defaults) {
        JsonFields f(*defaults, at);
        scene.effects.aoRadii = f.numbers("radii", scene.effects.aoRadii);
        if (scene.effects.aoRadii.empty()) throw makeError("{}: give at least one radius", f.at("radii"));
        for (double r : scene.effects.aoRadii) {
          if (!(r > 0.0) || r > 1e6) throw makeError("{}: radius {} is out of range (0, 1e6]", f.at("radii"), r);
        }
        f.rejectUnknown();
      }
    } else if (name == "motion_blur") {
      scene.effects.motionBlur = true;
      if (defaults) JsonFields(*defaults, at).rejectUnknown();
    } else {
      throw makeError("{}: unknown effect '{}' (ao, motion_blur)", at, name);
    }
  };
  if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_string()) {
        throw makeError("{}: expected an effect name, got {}", indexed(where, i), jsonTypeName(v[i]));
      }
      request(v[i].get<std::string>(), nullptr, indexed(where, i));
    }
  } else if (v.is_object()) {
    for (const auto& [name, defaults] : v.items()) request(name, &defaults, where + "." + name);
  } else {
    throw makeError("{}: expected a list of effect names or an object, got {}", where, jsonTypeName(v));
  }
}

}  // namespace

Scene parseManifest(const std::string& text, const fs::path& file, const SceneLoadOptions& options) {
  const std::string fname = file.string();
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for "1e400"
    throw makeError("{}: malformed JSON: {}", fname, e.what());
  }
  JsonFields top(doc, fname);
  Scene scene;
  scene.source = file;
  if (std::error_code ec; fs::is_regular_file(file, ec)) scene.assetFiles.push_back(fs::absolute(file));
  std::string stem = file.filename().string();
  for (const char* suffix : {".scene.json", ".json"}) {
    const std::string s = suffix;
    if (stem.size() > s.size() && stem.compare(stem.size() - s.size(), s.size(), s) == 0) {
      stem.resize(stem.size() - s.size());
      break;
    }
  }
  scene.name = top.string("name", stem);
  limits::checkName(scene.name, top.at("name"));
  scene.description = top.string("description", "");

  if (const json* r = top.value("resolution")) {
    if (!r->is_array() || r->size() != 2 || !(*r)[0].is_number_integer() ||
        !(*r)[1].is_number_integer()) {
      throw makeError("{}: expected [width, height] as two integers", top.at("resolution"));
    }
    const auto w = (*r)[0].get<long long>();
    const auto h = (*r)[1].get<long long>();
    if (w < 1 || h < 1 || w > kMaxResolution || h > kMaxResolution) {
      throw makeError("{}: {}x{} is out of range (each side 1..{})", top.at("resolution"), w, h,
                      kMaxResolution);
    }
    scene.resolution = {static_cast<int>(w), static_cast<int>(h)};
  }
  scene.framesPerSecond = positive(top, "frames_per_second", 30.0, 1e4);
  const dvec3 background = top.vector3("background", dvec3(0.0));
  limits::checkRadiance(background, top.at("background"));
  scene.background = vec3(background);
  if (const json* s = top.value("shutter")) {
    JsonFields f(*s, top.at("shutter"));
    scene.shutter.center = f.number("center", 0.5);
    scene.shutter.exposure = f.number("exposure", 0.5);
    if (scene.shutter.exposure < 0.0 || scene.shutter.exposure > 1.0) {
      throw makeError("{}: {} frames is out of range [0, 1]", f.at("exposure"), scene.shutter.exposure);
    }
    if (!(std::abs(scene.shutter.center) <= limits::kMaxFrameTime)) {
      throw makeError("{}: {} frames is beyond |t| <= {}", f.at("center"), scene.shutter.center,
                      limits::kMaxFrameTime);
    }
    f.rejectUnknown();
  }
  if (const json* l = top.value("lighting")) {
    JsonFields f(*l, top.at("lighting"));
    scene.lighting.ambient = f.number("ambient", 1.0);
    scene.lighting.strength = f.number("strength", 0.0);
    const dvec3 d = f.vector3("to_light", dvec3(0, 1, 0));
    auto radiance = [&](const char* key, double v) {
      if (!(v >= 0.0 && v <= limits::kMaxRadiance)) {
        throw makeError("{}: {} is outside [0, {}]", f.at(key), v, limits::kMaxRadiance);
      }
    };
    radiance("ambient", scene.lighting.ambient);
    radiance("strength", scene.lighting.strength);
    limits::checkTranslation(d, 1e6, f.at("to_light"));
    if (glm::length(d) < 1e-12) throw makeError("{}: zero direction", f.at("to_light"));
    scene.lighting.toLight = glm::normalize(d);
    f.rejectUnknown();
  }
  // The shutter comes first: motion is expressed relative to its center.
  readCamera(scene, *top.value("camera", true), top.at("camera"));
  readEffects(scene, *top.value("effects", true), top.at("effects"));

  const json* objects = top.value("objects", true);
  if (!objects->is_array() || objects->empty()) {
    throw makeError("{}: expected a non-empty array of objects", top.at("objects"));
  }
  for (std::size_t i = 0; i < objects->size(); ++i) {
    readObject(scene, (*objects)[i], indexed(top.at("objects"), i), i, file, options);
  }
  top.rejectUnknown();
  // Each field passed; now what they compose to, over the shutter.
  limits::checkSceneMagnitudes(scene, fname);
  return scene;
}

Scene loadManifest(const fs::path& file, const SceneLoadOptions& options) {
  // Checked before opening: opening a FIFO blocks until something writes to it.
  requireRegularFile(file, fmt::format("{}: cannot open scene manifest", file.string()));
  std::ifstream in(file, std::ios::binary);
  if (!in) throw makeError("{}: cannot open scene manifest", file.string());
  std::stringstream text;
  text << in.rdbuf();
  return parseManifest(text.str(), file, options);
}

}  // namespace fxt
