// Passes 5 and 6 of the AO on the GPU: one axis of the depth-aware separable bilateral blur
// (shaders/ao/bilateral_blur.comp). packed (rg32f: V, z) + tables -> blurred (rg32f: V, z).
#pragma once

#include "effects/ao/ao_params.h"
#include "effects/vulkan/command_recorder.h"
#include "effects/vulkan/compute_pipeline.h"
#include "effects/vulkan/glsl_compiler.h"
#include "effects/vulkan/gpu_buffer.h"
#include "effects/vulkan/vulkan_context.h"

namespace fxt {

class BilateralBlurPass {
 public:
  static constexpr const char* kShader = "ao/bilateral_blur.comp";
  static constexpr const char* kHorizontalName = "blur-h";
  static constexpr const char* kVerticalName = "blur-v";

  BilateralBlurPass(const vk::VulkanContext& context, const vk::GlslCompiler& compiler,
                    const AoVariant& variant);

  // Records the dispatch along `axis`; the input must be written and barriered, the output
  // prepared (and not the input: taps read neighbors the dispatch would be overwriting).
  void record(vk::CommandRecorder& commands, BlurAxis axis, const vk::GpuImage& source,
              const vk::GpuBuffer& tables, const vk::GpuImage& blurred,
              const AoEffectParams& params) const;

  [[nodiscard]] static const char* name(BlurAxis axis) {
    return axis == BlurAxis::Horizontal ? kHorizontalName : kVerticalName;
  }

 private:
  vk::ComputePipeline pipeline_;
};

}  // namespace fxt
