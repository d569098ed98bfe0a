// `fxtruth scenes`: the built-in scene library with what each scene asks for.
#include <fmt/format.h>

#include "app/verbs.h"
#include "scenes/scene_library.h"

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
      return 0;
    };
  });
}

}  // namespace fxt::app
