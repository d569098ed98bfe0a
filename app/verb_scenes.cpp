// `fxtruth scenes`: the built-in scene library with what each scene asks for, and the stress
// scene families with their parameters (a stress scene is named by its values).
#include <fmt/format.h>

#include "app/verbs.h"
#include "scenes/scene_library.h"
#include "scenes/stress_scene.h"

namespace fxt::app {

void addScenesVerb(CLI::App& app, VerbRun& run) {
  auto* cmd = app.add_subcommand("scenes", "List the built-in scenes and the effects each asks for");
  cmd->callback([&run] {
    run = [] {
      fmt::print("{:<14} {:<16} {:>9} {:>9} {:>7}  {}\n", "scene", "effects", "size", "triangles",
                 "motion", "description");
      for (const auto& entry : builtinScenes()) {
        const Scene scene = loadScene(entry.name);
        std::string effects;
        for (Effect e : {Effect::AmbientOcclusion, Effect::MotionBlur}) {
          if (scene.effects.wants(e)) effects += (effects.empty() ? "" : ",") + std::string(effectName(e));
        }
        fmt::print("{:<14} {:<16} {:>9} {:>9} {:>7}  {}\n", scene.name, effects,
                   fmt::format("{}x{}", scene.resolution.x, scene.resolution.y),
                   scene.triangleCount(), scene.hasMotion() ? "yes" : "no", scene.description);
      }
      fmt::print("\nscene folder: {}\n", builtinSceneDir().string());
      fmt::print("\nstress families (scene names like {}slab.distance_m=1000.gap_m=0.01; docs/stability.md):\n",
                 kStressPrefix);
      for (const StressFamily& family : stressFamilies()) {
        std::string effects = family.ao ? "ao" : "";
        if (family.motionBlur) effects += (effects.empty() ? "" : ",") + std::string("motion_blur");
        fmt::print("{}{:<10} {:<16} {}\n", kStressPrefix, family.name, effects, family.description);
        for (const StressParameter& p : family.parameters) {
          fmt::print("    {:<16} [{}, {}], default {}{}  {}\n", p.name, p.min, p.max, p.fallback,
                     p.integer ? ", integer" : "", p.meaning);
        }
      }
      return 0;
    };
  });
}

}  // namespace fxt::app
