// Pass 3 of the AO on the GPU: the depth pyramid, level by level, by rotated-grid subsampling
// (shaders/ao/depth_mip.comp), inside the depth mip atlas. Nothing to record at 1 level.
// depth mip atlas (r32f, level 0 written) + tables -> the atlas with levels 1.. written.
#pragma once

#include "effects/ao/ao_params.h"
#include "effects/vulkan/command_recorder.h"
#include "effects/vulkan/compute_pipeline.h"
#include "effects/vulkan/glsl_compiler.h"
#include "effects/vulkan/gpu_buffer.h"
#include "effects/vulkan/vulkan_context.h"

namespace fxt {

class DepthMipPass {
 public:
  static constexpr const char* kShader = "ao/depth_mip.comp";
  static constexpr const char* kName = "depth-mips";

  DepthMipPass(const vk::VulkanContext& context, const vk::GlslCompiler& compiler,
               const AoVariant& variant);

  // Records one dispatch per level 1..mipLevels-1; level 0 must be written and barriered.
  void record(vk::CommandRecorder& commands, const vk::GpuImage& atlas, const vk::GpuBuffer& tables,
              const AoEffectParams& params) const;

 private:
  vk::ComputePipeline pipeline_;
};

}  // namespace fxt
