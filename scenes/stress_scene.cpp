#include "scenes/stress_scene.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <glm/geometric.hpp>

#include "core/error.h"
#include "scenes/manifest_loader.h"
#include "scenes/scene_library.h"

namespace fxt {

namespace {

using nlohmann::json;

constexpr double kNear = 0.05;  // m: the camera's near plane; the far plane is near * ratio
constexpr double kFovY = 40.0;  // degrees
constexpr double kDefaultRadius = 0.25;  // m: the AO radius a spec setting may override

// Shared by every family: where the rig stands, the depth range, the shutter, the image size.
std::vector<StressParameter> sharedParameters() {
  return {
      {"distance_m", 0.0, 1e6, 0.0, false,
       "how far the whole rig (camera included) stands from the world origin, along a horizontal diagonal"},
      {"exposure", 0.0, 1.0, 0.5, false, "shutter exposure in frames (0: the sharp frame)"},
      {"height_px", 1.0, 16384.0, 90.0, true, "image height (also the spec's resolution when not given)", true},
      {"near_far_ratio", 2.0, 1e9, 2e5, false, "far / near of the camera (near 0.05 m): what D24 / D32F depth quantize over"},
      {"width_px", 1.0, 16384.0, 160.0, true, "image width (also the spec's resolution when not given)", true},
  };
}

std::vector<StressParameter> withShared(std::vector<StressParameter> own) {
  for (auto& p : sharedParameters()) own.push_back(std::move(p));
  std::sort(own.begin(), own.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return own;
}

// How far the camera stands from what it looks at, its field of view narrowed to keep the
// framing: the content's depth grows while its image stays, so depth formats lose what
// z^2 / near costs them (docs/stability.md). At 400 the slab's field of view is down to the
// manifest's least, 0.1 degrees.
StressParameter viewParameter(double fallback) {
  return {"view_m", 0.25, 400.0, fallback, false,
          "camera to the point it looks at, the field of view narrowed to keep the framing"};
}

std::vector<StressFamily> makeFamilies() {
  std::vector<StressFamily> f;
  f.push_back({"coplanar", "a decal quad offset_m above a floor (0: coplanar faces) beside a box",
               withShared({{"offset_m", 0.0, 1.0, 0.0, false, "height of the decal over the floor", true},
                           viewParameter(2.0)}),
               true, false});
  f.push_back({"grazing", "a tilted plane with a box on it, seen at angle_deg from its normal",
               withShared({{"angle_deg", 0.0, 89.99, 60.0, false,
                            "angle between the view direction and the plane's normal (89.99: edge-on)"},
                           viewParameter(3.0)}),
               true, false});
  f.push_back({"slab", "two thin slabs stacked on a floor: thickness_m each, gap_m apart",
               withShared({{"gap_m", 0.0, 10.0, 0.01, false, "gap between the slabs (0: touching faces)", true},
                           {"thickness_m", 1e-4, 1.0, 0.01, false, "thickness of each slab", true},
                           viewParameter(1.0)}),
               true, false});
  f.push_back({"velocity", "a box sliding across a checkered wall at speed_px",
               withShared({{"speed_px", 0.0, 1e7, 8.0, false,
                            "the box's velocity as the G-buffer holds it: half its screen displacement over the exposure"}}),
               false, true});
  return f;
}

const StressParameter& parameterOf(const StressFamily& family, const std::string& name, const std::string& where) {
  for (const auto& p : family.parameters) {
    if (p.name == name) return p;
  }
  std::string names;
  for (const auto& p : family.parameters) names += (names.empty() ? "" : ", ") + p.name;
  throw makeError("{}unknown parameter '{}' of stress family '{}' ({})", where, name, family.name, names);
}

void checkValue(const StressFamily& family, const StressParameter& p, double v, const std::string& where) {
  if (!std::isfinite(v) || v < p.min || v > p.max) {
    throw makeError("{}{}: {} = {} must be in [{}, {}]", where, family.name, p.name, v, p.min, p.max);
  }
  if (p.integer && v != std::floor(v)) {
    throw makeError("{}{}: {} = {} must be an integer", where, family.name, p.name, v);
  }
}

std::string formatValue(double v) { return fmt::format("{}", v); }

json vec(double x, double y, double z) { return json::array({x, y, z}); }

}  // namespace

const std::vector<StressFamily>& stressFamilies() {
  static const std::vector<StressFamily> families = makeFamilies();
  return families;
}

const StressFamily& stressFamily(const std::string& name) {
  for (const auto& f : stressFamilies()) {
    if (f.name == name) return f;
  }
  std::string names;
  for (const auto& f : stressFamilies()) names += (names.empty() ? "" : ", ") + f.name;
  throw makeError("unknown stress family '{}' ({})", name, names);
}

double StressPoint::value(const std::string& parameter) const {
  if (const auto it = values.find(parameter); it != values.end()) return it->second;
  return parameterOf(stressFamily(family), parameter, "").fallback;
}

bool isStressSceneName(const std::string& name) { return name.rfind(kStressPrefix, 0) == 0; }

std::string stressSceneName(const StressPoint& point) {
  const StressFamily& family = stressFamily(point.family);
  std::string name = kStressPrefix + family.name;
  for (const auto& [key, v] : point.values) {  // std::map: parameter-name order
    checkValue(family, parameterOf(family, key, ""), v, "");
    name += "." + key + "=" + formatValue(v);
  }
  return name;
}

StressPoint parseStressName(const std::string& name, const std::string& where) {
  const std::string prefix = where.empty() ? "" : where + ": ";
  if (!isStressSceneName(name)) throw makeError("{}'{}' is not a stress scene name (stress-<family>...)", prefix, name);
  // Values hold dots ("0.01"): a piece without '=' continues the previous value.
  std::vector<std::string> pieces;
  const std::string rest = name.substr(std::string(kStressPrefix).size());
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = rest.find('.', start);
    std::string piece = rest.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (pieces.empty() || piece.find('=') != std::string::npos) {
      pieces.push_back(std::move(piece));
    } else if (pieces.size() > 1) {
      pieces.back() += "." + piece;
    } else {
      throw makeError("{}'{}': expected .<parameter>=<value> after the family, got '{}'", prefix, name, piece);
    }
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  StressPoint point;
  point.family = stressFamily(pieces.front()).name;
  const StressFamily& family = stressFamily(point.family);
  for (std::size_t i = 1; i < pieces.size(); ++i) {
    const std::size_t eq = pieces[i].find('=');
    const std::string key = pieces[i].substr(0, eq), text = pieces[i].substr(eq + 1);
    const StressParameter& p = parameterOf(family, key, prefix);
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size()) {
      throw makeError("{}{}: {} = '{}' is not a number", prefix, family.name, key, text);
    }
    checkValue(family, p, v, prefix);
    if (!point.values.emplace(key, v).second) {
      throw makeError("{}{}: {} is given twice", prefix, family.name, key);
    }
  }
  return point;
}

std::string stressManifest(const StressPoint& point) {
  const StressFamily& family = stressFamily(point.family);
  const double d = point.value("distance_m");
  const dvec3 o(d * M_SQRT1_2, 0.0, -d * M_SQRT1_2);  // the rig's origin
  const auto at = [&](double x, double y, double z) { return vec(o.x + x, o.y + y, o.z + z); };
  const double exposure = point.value("exposure");
  const int width = static_cast<int>(point.value("width_px")), height = static_cast<int>(point.value("height_px"));

  json m;
  m["name"] = stressSceneName(point);
  m["description"] = fmt::format("Stress scene: {}", family.description);
  m["resolution"] = json::array({width, height});
  m["background"] = vec(0.6, 0.7, 0.9);
  m["lighting"] = {{"ambient", 0.4}, {"strength", 0.6}, {"to_light", vec(0.2, 1.0, 0.3)}};
  m["shutter"] = {{"center", 0.5}, {"exposure", exposure}};
  json effects = json::object();
  if (family.ao) effects["ao"] = {{"radii", json::array({kDefaultRadius})}};
  if (family.motionBlur) effects["motion_blur"] = json::object();
  m["effects"] = effects;
  const double farPlane = kNear * point.value("near_far_ratio");
  json camera = {{"fov_y_deg", kFovY}, {"near", kNear}, {"far", farPlane}};
  // The camera at `position` looking at `lookAt` (rig coordinates), moved along that line to
  // view_m where the family has it, the field of view narrowed alike.
  const auto aim = [&](dvec3 position, dvec3 lookAt) {
    const dvec3 offset = position - lookAt;
    const double base = glm::length(offset);
    double view = base;
    for (const auto& p : family.parameters) {
      if (p.name == "view_m") view = point.value("view_m");
    }
    const dvec3 eye = lookAt + offset * (view / base);
    camera["position"] = at(eye.x, eye.y, eye.z);
    camera["look_at"] = at(lookAt.x, lookAt.y, lookAt.z);
    camera["fov_y_deg"] = 2.0 * std::atan(std::tan(0.5 * kFovY * M_PI / 180.0) * base / view) * 180.0 / M_PI;
  };
  json objects = json::array();
  const json checkerFloor = {{"base_color", vec(0.7, 0.7, 0.7)}, {"checker", {{"squares", 16}, {"color", vec(0.35, 0.35, 0.35)}}}};

  if (family.name == "slab") {
    const double t = point.value("thickness_m"), g = point.value("gap_m");
    aim({0.0, 0.65, 0.8}, {0.0, 0.05, 0.0});  // 1 m away
    objects.push_back({{"name", "floor"}, {"shape", "plane"}, {"size", {4, 4}}, {"transform", {{"translation", at(0, 0, 0)}}},
                       {"material", checkerFloor}});
    objects.push_back({{"name", "lower-slab"}, {"shape", "box"}, {"size", vec(1.0, t, 0.6)},
                       {"transform", {{"translation", at(0, 0.5 * t, 0)}}}, {"material", {{"base_color", vec(0.2, 0.4, 0.9)}}}});
    objects.push_back({{"name", "upper-slab"}, {"shape", "box"}, {"size", vec(0.8, t, 0.4)},
                       {"transform", {{"translation", at(0, 1.5 * t + g, 0)}}}, {"material", {{"base_color", vec(0.9, 0.9, 0.2)}}}});
  } else if (family.name == "coplanar") {
    aim({0.0, 1.2, 1.6}, {0.0, 0.0, 0.0});  // 2 m away
    objects.push_back({{"name", "floor"}, {"shape", "plane"}, {"size", {4, 4}}, {"transform", {{"translation", at(0, 0, 0)}}},
                       {"material", checkerFloor}});
    objects.push_back({{"name", "decal"}, {"shape", "quad"}, {"size", {1.0, 1.0}},
                       {"transform", {{"translation", at(-0.2, point.value("offset_m"), 0.0)}, {"rotation_deg", vec(-90, 0, 0)}}},
                       {"material", {{"base_color", vec(0.9, 0.2, 0.2)}}}});
    objects.push_back({{"name", "box"}, {"shape", "box"}, {"size", vec(0.4, 0.4, 0.4)},
                       {"transform", {{"translation", at(0.55, 0.2, -0.2)}}}, {"material", {{"base_color", vec(0.3, 0.8, 0.5)}}}});
  } else if (family.name == "grazing") {
    // The quad faces +z; turned by -angle about x its normal is (0, sin a, cos a), a from the
    // camera's view direction (+z back to the camera). The box sits on it, turned alike.
    const double a = point.value("angle_deg"), r = a * M_PI / 180.0;
    aim({0.0, 0.0, 3.0}, {0.0, 0.0, 0.0});
    objects.push_back({{"name", "plane"}, {"shape", "quad"}, {"size", {3.0, 3.0}},
                       {"transform", {{"translation", at(0, 0, 0)}, {"rotation_deg", vec(-a, 0, 0)}}}, {"material", checkerFloor}});
    objects.push_back({{"name", "box"}, {"shape", "box"}, {"size", vec(0.5, 0.5, 0.5)},
                       {"transform", {{"translation", at(0.3, 0.25 * std::sin(r), 0.25 * std::cos(r))}, {"rotation_deg", vec(-a, 0, 0)}}},
                       {"material", {{"base_color", vec(0.8, 0.5, 0.3)}}}});
  } else {
    FXT_CHECK(family.name == "velocity");
    // speed_px = 0.5 v e / (meters per pixel at the depth of the box's front face): v in m/frame.
    constexpr double kDepth = 3.0, kHalfBox = 0.3;
    const double focal = 0.5 * height / std::tan(0.5 * kFovY * M_PI / 180.0);
    const double speed = exposure > 0.0 ? 2.0 * point.value("speed_px") * kDepth / (focal * exposure) : 0.0;
    aim({0.0, 0.0, kDepth + kHalfBox}, {0.0, 0.0, 0.0});
    objects.push_back({{"name", "wall"}, {"shape", "quad"}, {"size", {8.0, 5.0}}, {"transform", {{"translation", at(0, 0, -1.0)}}},
                       {"material", checkerFloor}});
    json box = {{"name", "box"}, {"shape", "box"}, {"size", vec(2 * kHalfBox, 2 * kHalfBox, 2 * kHalfBox)}, {"transform", {{"translation", at(0, 0, 0)}}},
                {"material", {{"base_color", vec(0.9, 0.9, 0.9)}, {"checker", {{"squares", 4}, {"color", vec(0.1, 0.1, 0.1)}}}}}};
    if (speed > 0.0) box["motion"] = {{"linear_velocity", vec(speed, 0.0, 0.0)}};
    objects.push_back(box);
  }
  m["camera"] = camera;
  m["objects"] = objects;
  return m.dump(1);
}

Scene stressScene(const std::string& name, std::optional<ivec2> resolution) {
  StressPoint point = parseStressName(name);
  // The spec's resolution stands for sizes the name leaves out, so that speeds in pixels are
  // pixels of the image rendered.
  if (resolution) {
    point.values.try_emplace("width_px", resolution->x);
    point.values.try_emplace("height_px", resolution->y);
  }
  Scene scene = parseManifest(stressManifest(point), builtinSceneDir() / (name + ".scene.json"));
  scene.name = name;  // the name asked for, not the one with the size filled in
  scene.source.clear();
  return scene;
}

}  // namespace fxt
