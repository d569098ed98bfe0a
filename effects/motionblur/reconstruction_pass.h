// Pass 4 of 4 on the GPU: the reconstruction gather (shaders/motionblur/reconstruct.comp).
// color (rgba32f) + packed (rgba32f) + neighbor max (rg32f) -> blurred color (rgba32f).
#pragma once

#include "effects/motionblur/motion_blur_params.h"
#include "effects/vulkan/command_recorder.h"
#include "effects/vulkan/compute_pipeline.h"
#include "effects/vulkan/glsl_compiler.h"
#include "effects/vulkan/vulkan_context.h"

namespace fxt {

class ReconstructionPass {
 public:
  static constexpr const char* kShader = "motionblur/reconstruct.comp";
  static constexpr const char* kName = "reconstruction";

  ReconstructionPass(const vk::VulkanContext& context, const vk::GlslCompiler& compiler,
                     const MotionBlurVariant& variant);

  // Records the dispatch; the inputs must be written and barriered, the output prepared.
  void record(vk::CommandRecorder& commands, const vk::GpuImage& color, const vk::GpuImage& packed,
              const vk::GpuImage& neighborMax, const vk::GpuImage& output,
              const MotionBlurParams& params) const;

 private:
  vk::ComputePipeline pipeline_;
};

}  // namespace fxt
