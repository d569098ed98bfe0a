// The screen-space AO on a Vulkan device: camera-space z, normals, depth mips, the gather and
// the two axes of the bilateral blur, recorded into one submission, each timed with device
// timestamps.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include <filesystem>
#include <optional>
#include <vector>

#include "core/image.h"
#include "effects/ao/ao_gather_pass.h"
#include "effects/ao/ao_inputs.h"
#include "effects/ao/ao_params.h"
#include "effects/ao/bilateral_blur_pass.h"
#include "effects/ao/camera_space_z_pass.h"
#include "effects/ao/depth_mip_pass.h"
#include "effects/ao/normal_pass.h"
#include "effects/texel_grid.h"
#include "effects/vulkan/timestamp_pool.h"

namespace fxt {

struct AoRunOptions {
  bool keepIntermediates = false;  // also read back every pass's output
  // Only the device times: nothing read back or checked (visibility and mask stay empty). For
  // timing repeats of inputs whose output an earlier run gave.
  bool timesOnly = false;
};

// What each pass wrote, read back from the device (parity tests compare them with the twin).
struct AoIntermediates {
  AoStoredInputs stored;             // what the input images held (production formats applied)
  TexelGrid<float> atlas;            // camera-space z, every level (texels no level covers: 0)
  TexelGrid<glm::vec4> normals;      // unit camera-space, w 0
  TexelGrid<glm::vec2> gathered;     // (V, z) before the blur
  TexelGrid<glm::vec2> blurredX;     // (V, z) after the horizontal blur; empty without blur
  TexelGrid<glm::vec2> blurred;      // (V, z) after both axes; empty without blur
};

struct AoEffectRun {
  AoEffectParams params;
  TexelGrid<float> visibility;  // V in [0, 1], 1 = unoccluded; 1 on sky
  TexelGrid<float> mask;        // 1 where a surface is, 0 on sky
  std::optional<AoIntermediates> intermediates;
  std::vector<vk::PassTime> passTimes;  // camera-space-z, normals, [depth-mips], gather, [blur-h, blur-v]
  AoInputHealth health;
};

class AoEffect {
 public:
  // Compiles the shaders (from the compiler's shader folder) and builds their pipelines for the
  // settings' variant. Throws fxt::Error for bad settings or a shader that fails to compile.
  AoEffect(const vk::VulkanContext& context, const vk::GlslCompiler& compiler,
           AoEffectSettings settings);

  // One image through the passes, at the inputs' size, with the inputs' camera.
  [[nodiscard]] AoEffectRun run(const AoEffectInputs& inputs, const AoRunOptions& options = {}) const;

  [[nodiscard]] const AoEffectSettings& settings() const { return settings_; }
  [[nodiscard]] const vk::DeviceInfo& device() const { return context_.info(); }
  [[nodiscard]] const std::filesystem::path& shaderRoot() const { return shaderRoot_; }

 private:
  const vk::VulkanContext& context_;
  AoEffectSettings settings_;
  std::filesystem::path shaderRoot_;
  CameraSpaceZPass cameraSpaceZ_;
  NormalPass normals_;
  DepthMipPass depthMips_;
  AoGatherPass gather_;
  BilateralBlurPass blur_;
};

// The result as an image: ao.V and ao.mask, with the settings, device, shader folder, pass times
// and any replaced input values as metadata.
[[nodiscard]] Image aoEffectImage(const AoEffect& effect, const AoEffectRun& run);

}  // namespace fxt
