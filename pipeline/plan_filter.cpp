#include "pipeline/plan_filter.h"

#include <algorithm>

#include "core/error.h"
#include "pipeline/tolerances.h"

namespace fxt {

namespace {

bool anyMatches(const std::vector<std::string>& globs, const std::string& a, const std::string& b = {}) {
  if (globs.empty()) return true;
  return std::any_of(globs.begin(), globs.end(),
                     [&](const std::string& g) { return globMatch(g, a) || (!b.empty() && globMatch(g, b)); });
}

}  // namespace

bool PlanFilter::matches(const std::string& sceneId, const std::string& sceneName, const std::string& effect,
                         const std::string& setting) const {
  return anyMatches(scenes, sceneId, sceneName) && anyMatches(effects, effect) && anyMatches(settings, setting);
}

std::string PlanFilter::describe() const {
  std::string out;
  const auto add = [&](const char* key, const std::vector<std::string>& globs) {
    for (const auto& g : globs) out += (out.empty() ? "" : " ") + std::string(key) + "=" + g;
  };
  add("scene", scenes);
  add("effect", effects);
  add("setting", settings);
  return out.empty() ? "none" : out;
}

PlanFilter parsePlanFilter(const std::vector<std::string>& items) {
  PlanFilter f;
  for (const auto& item : items) {
    const auto eq = item.find('=');
    const std::string key = eq == std::string::npos ? "scene" : item.substr(0, eq);
    const std::string glob = eq == std::string::npos ? item : item.substr(eq + 1);
    if (glob.empty()) throw makeError("--filter '{}': an empty pattern matches nothing", item);
    if (key == "scene") {
      f.scenes.push_back(glob);
    } else if (key == "effect") {
      f.effects.push_back(glob);
    } else if (key == "setting") {
      f.settings.push_back(glob);
    } else {
      throw makeError("--filter '{}': unknown key '{}' (scene, effect, setting)", item, key);
    }
  }
  return f;
}

}  // namespace fxt
