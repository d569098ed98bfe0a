#include "effects/ao/bilateral_blur_pass.h"

#include "core/error.h"
#include "effects/ao/ao_pipeline.h"

namespace fxt {

BilateralBlurPass::BilateralBlurPass(const vk::VulkanContext& context,
                                     const vk::GlslCompiler& compiler, const AoVariant& variant)
    : pipeline_(makeAoPipeline(context, compiler, kShader,
                               {vk::DescriptorKind::StorageImage, vk::DescriptorKind::StorageBuffer,
                                vk::DescriptorKind::StorageImage},
                               variant)) {}

void BilateralBlurPass::record(vk::CommandRecorder& commands, BlurAxis axis,
                               const vk::GpuImage& source, const vk::GpuBuffer& tables,
                               const vk::GpuImage& blurred, const AoEffectParams& params) const {
  FXT_CHECK_MSG(&source != &blurred, "the blur cannot run in place");
  const vk::Resource resources[] = {&source, &tables, &blurred};
  shader::AoConstants c = params.constants;
  c.blurAxis = static_cast<int>(axis);
  commands.dispatch(pipeline_, resources, pushConstantBytes(c), aoGroupsFor(c.width),
                    aoGroupsFor(c.height));
}

}  // namespace fxt
