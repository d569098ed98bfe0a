// Pass 3 of 4 on the GPU: the longest tile-max velocity over each tile's 3 x 3 neighborhood
// (shaders/motionblur/neighbor_max.comp). tile max (rg32f) -> neighbor max (rg32f, px).
#pragma once

#include "effects/motionblur/motion_blur_params.h"
#include "effects/vulkan/command_recorder.h"
#include "effects/vulkan/compute_pipeline.h"
#include "effects/vulkan/glsl_compiler.h"
#include "effects/vulkan/vulkan_context.h"

namespace fxt {

class NeighborMaxPass {
 public:
  static constexpr const char* kShader = "motionblur/neighbor_max.comp";
  static constexpr const char* kName = "neighbor-max";

  NeighborMaxPass(const vk::VulkanContext& context, const vk::GlslCompiler& compiler,
                  const MotionBlurVariant& variant);

  // Records the dispatch; the inputs must be written and barriered, the output prepared.
  void record(vk::CommandRecorder& commands, const vk::GpuImage& tileMax,
              const vk::GpuImage& neighborMax, const MotionBlurParams& params) const;

 private:
  vk::ComputePipeline pipeline_;
};

}  // namespace fxt
