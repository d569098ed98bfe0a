// Shared pieces of the effects tests: one lavapipe context per test process, the built-in
// shader compiler, real G-buffers rendered from the built-in scenes, synthetic inputs, and
// float comparison in ULPs.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <string>

#include "core/progress.h"
#include "effects/motionblur/motion_blur_inputs.h"
#include "effects/vulkan/glsl_compiler.h"
#include "effects/vulkan/vulkan_context.h"
#include "groundtruth/gbuffer.h"
#include "scenes/scene_library.h"

namespace fxt::testing {

// lavapipe, no pipeline cache on disk (tests never write outside their temp folders). Vulkan
// missing is a failure here, not a skip: CI has lavapipe.
inline const vk::VulkanContext& lavapipe() {
  static const vk::VulkanContext context([] {
    vk::VulkanOptions options;
    options.pipelineCacheDir.clear();
    return options;
  }());
  return context;
}

inline const vk::GlslCompiler& builtinShaders() {
  static const vk::GlslCompiler compiler;
  return compiler;
}

// The G-buffer of built-in `scene` at width x height, as the motion blur reads it.
inline MotionBlurInputs sceneInputs(const std::string& scene, int width, int height) {
  Progress::setQuiet(true);
  Scene s = loadScene(scene);
  s.resolution = {width, height};
  EmbreeDevice device;
  RayScene rays(s, device);
  return motionBlurInputs(renderGBuffer(rays));
}

struct SyntheticField {
  std::function<glm::vec3(int, int)> color = [](int, int) { return glm::vec3(0.5f); };
  std::function<glm::vec2(int, int)> velocity = [](int, int) { return glm::vec2(0.0f); };
  std::function<float(int, int)> depth = [](int, int) { return 1.0f; };
};

inline MotionBlurInputs syntheticInputs(int width, int height, const SyntheticField& f) {
  MotionBlurInputs in{TexelGrid<glm::vec4>(width, height), TexelGrid<glm::vec2>(width, height),
                      TexelGrid<float>(width, height)};
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      in.color.at(x, y) = glm::vec4(f.color(x, y), 1.0f);
      in.velocity.at(x, y) = f.velocity(x, y);
      in.depth.at(x, y) = f.depth(x, y);
    }
  }
  return in;
}

// Distance in units in the last place between two finite floats (0: the same bits, or +-0).
inline std::int64_t ulpDistance(float a, float b) {
  const auto ordered = [](float f) {
    std::int32_t i;
    std::memcpy(&i, &f, sizeof(i));
    return i < 0 ? std::int64_t(std::numeric_limits<std::int32_t>::min()) - i : std::int64_t(i);
  };
  return std::llabs(ordered(a) - ordered(b));
}

inline bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

// A times-only run (the sweep's timing repeats) reports the passes a full run does, in its
// order, each with a time.
template <typename Run>
void expectSamePassesTimed(const Run& full, const Run& timesOnly) {
  ASSERT_EQ(timesOnly.passTimes.size(), full.passTimes.size());
  for (std::size_t i = 0; i < timesOnly.passTimes.size(); ++i) {
    EXPECT_EQ(timesOnly.passTimes[i].pass, full.passTimes[i].pass);
    EXPECT_GT(timesOnly.passTimes[i].nanoseconds, 0.0) << timesOnly.passTimes[i].pass;
  }
}

}  // namespace fxt::testing
