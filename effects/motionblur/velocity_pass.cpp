#include "effects/motionblur/velocity_pass.h"

#include "effects/motionblur/motion_blur_pipeline.h"

namespace fxt {

VelocityPass::VelocityPass(const vk::VulkanContext& context, const vk::GlslCompiler& compiler,
                           const MotionBlurVariant& variant)
    : pipeline_(makeMotionBlurPipeline(context, compiler, kShader, 3, variant)) {}

void VelocityPass::record(vk::CommandRecorder& commands, const vk::GpuImage& velocity,
                          const vk::GpuImage& depth, const vk::GpuImage& packed,
                          const MotionBlurParams& params) const {
  const vk::Resource resources[] = {&velocity, &depth, &packed};
  const auto& c = params.constants;
  commands.dispatch(pipeline_, resources, pushConstantBytes(params), groupsFor(c.width),
                    groupsFor(c.height));
}

}  // namespace fxt
