#include "effects/motionblur/reconstruction_pass.h"

#include "effects/motionblur/motion_blur_pipeline.h"

namespace fxt {

ReconstructionPass::ReconstructionPass(const vk::VulkanContext& context,
                                       const vk::GlslCompiler& compiler,
                                       const MotionBlurVariant& variant)
    : pipeline_(makeMotionBlurPipeline(context, compiler, kShader, 4, variant)) {}

void ReconstructionPass::record(vk::CommandRecorder& commands, const vk::GpuImage& color,
                                const vk::GpuImage& packed, const vk::GpuImage& neighborMax,
                                const vk::GpuImage& output, const MotionBlurParams& params) const {
  const vk::Resource resources[] = {&color, &packed, &neighborMax, &output};
  const auto& c = params.constants;
  commands.dispatch(pipeline_, resources, pushConstantBytes(params), groupsFor(c.width),
                    groupsFor(c.height));
}

}  // namespace fxt
