// Pass 1 of 4 on the GPU: velocity clamp to the max radius, 0..1 encode (quantized per the
// settings) and packing with depth (shaders/motionblur/velocity_encode.comp).
// velocity (rg32f, px) + depth (r32f) -> packed (rgba32f: encoded velocity xy, depth z).
#pragma once

#include "effects/motionblur/motion_blur_params.h"
#include "effects/vulkan/command_recorder.h"
#include "effects/vulkan/compute_pipeline.h"
#include "effects/vulkan/glsl_compiler.h"
#include "effects/vulkan/vulkan_context.h"

namespace fxt {

class VelocityPass {
 public:
  static constexpr const char* kShader = "motionblur/velocity_encode.comp";
  static constexpr const char* kName = "velocity";

  VelocityPass(const vk::VulkanContext& context, const vk::GlslCompiler& compiler,
               const MotionBlurVariant& variant);

  // Records the dispatch; the inputs must be written and barriered, the output prepared.
  void record(vk::CommandRecorder& commands, const vk::GpuImage& velocity,
              const vk::GpuImage& depth, const vk::GpuImage& packed,
              const MotionBlurParams& params) const;

 private:
  vk::ComputePipeline pipeline_;
};

}  // namespace fxt
