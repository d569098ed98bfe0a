// The motion blur on a Vulkan device: the four passes (velocity, TileMax, NeighborMax,
// reconstruction) recorded into one submission, each timed with device timestamps.
#pragma once

#include <filesystem>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>
#include <optional>
#include <vector>

#include "core/image.h"
#include "effects/motionblur/motion_blur_inputs.h"
#include "effects/motionblur/motion_blur_params.h"
#include "effects/motionblur/neighbor_max_pass.h"
#include "effects/motionblur/reconstruction_pass.h"
#include "effects/motionblur/tile_max_pass.h"
#include "effects/motionblur/velocity_pass.h"
#include "effects/texel_grid.h"
#include "effects/vulkan/timestamp_pool.h"

namespace fxt {

struct MotionBlurRunOptions {
  bool keepIntermediates = false;  // also read back packed, tile max and neighbor max
  // Only the device times: nothing read back or checked (the output stays empty). For timing
  // repeats of inputs whose output an earlier run gave.
  bool timesOnly = false;
};

// What each pass wrote, read back from the device (parity tests compare them with the twin).
struct MotionBlurIntermediates {
  TexelGrid<glm::vec4> packed;
  TexelGrid<glm::vec2> tileMax;
  TexelGrid<glm::vec2> neighborMax;
};

struct MotionBlurRun {
  MotionBlurParams params;
  TexelGrid<glm::vec4> output;  // rgb, a = 1
  std::optional<MotionBlurIntermediates> intermediates;
  std::vector<vk::PassTime> passTimes;  // velocity, tile-max, neighbor-max, reconstruction
  InputHealth health;
};

class MotionBlurEffect {
 public:
  // Compiles the four shaders (from the compiler's shader folder) and builds their pipelines
  // for the settings' variant. Throws fxt::Error for bad settings or a shader that fails.
  // `context` must outlive the effect; the compiler is needed only here.
  MotionBlurEffect(const vk::VulkanContext& context, const vk::GlslCompiler& compiler,
                   MotionBlurSettings settings);

  // One image through the four passes, at the inputs' size.
  [[nodiscard]] MotionBlurRun run(const MotionBlurInputs& inputs,
                                  const MotionBlurRunOptions& options = {}) const;

  [[nodiscard]] const MotionBlurSettings& settings() const { return settings_; }
  [[nodiscard]] const vk::DeviceInfo& device() const { return context_.info(); }
  [[nodiscard]] const std::filesystem::path& shaderRoot() const { return shaderRoot_; }

 private:
  const vk::VulkanContext& context_;
  MotionBlurSettings settings_;
  std::filesystem::path shaderRoot_;
  VelocityPass velocity_;
  TileMaxPass tileMax_;
  NeighborMaxPass neighborMax_;
  ReconstructionPass reconstruction_;
};

// The result as an image: color.R/G/B, with the settings, device, shader folder, pass times and
// any replaced input values as metadata.
[[nodiscard]] Image motionBlurImage(const MotionBlurEffect& effect, const MotionBlurRun& run);

}  // namespace fxt
