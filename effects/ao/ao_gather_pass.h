// Pass 4 of the AO on the GPU: the obscurance gather over the spiral taps
// (shaders/ao/ao_gather.comp). depth mip atlas (r32f) + normals (rgba32f) + tables ->
// packed (rg32f: visibility V in [0, 1], camera-space z for the blur).
#pragma once

#include "effects/ao/ao_params.h"
#include "effects/vulkan/command_recorder.h"
#include "effects/vulkan/compute_pipeline.h"
#include "effects/vulkan/glsl_compiler.h"
#include "effects/vulkan/gpu_buffer.h"
#include "effects/vulkan/vulkan_context.h"

namespace fxt {

class AoGatherPass {
 public:
  static constexpr const char* kShader = "ao/ao_gather.comp";
  static constexpr const char* kName = "gather";

  AoGatherPass(const vk::VulkanContext& context, const vk::GlslCompiler& compiler,
               const AoVariant& variant);

  // Records the dispatch; the inputs must be written and barriered, the output prepared.
  void record(vk::CommandRecorder& commands, const vk::GpuImage& atlas, const vk::GpuImage& normals,
              const vk::GpuBuffer& tables, const vk::GpuImage& packed,
              const AoEffectParams& params) const;

 private:
  vk::ComputePipeline pipeline_;
};

}  // namespace fxt
