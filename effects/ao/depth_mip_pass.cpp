#include "effects/ao/depth_mip_pass.h"

#include "effects/ao/ao_pipeline.h"

namespace fxt {

DepthMipPass::DepthMipPass(const vk::VulkanContext& context, const vk::GlslCompiler& compiler,
                           const AoVariant& variant)
    : pipeline_(makeAoPipeline(context, compiler, kShader,
                               {vk::DescriptorKind::StorageImage, vk::DescriptorKind::StorageBuffer},
                               variant)) {}

void DepthMipPass::record(vk::CommandRecorder& commands, const vk::GpuImage& atlas,
                          const vk::GpuBuffer& tables, const AoEffectParams& params) const {
  const vk::Resource resources[] = {&atlas, &tables};
  for (int m = 1; m < params.constants.mipLevels; ++m) {
    if (m > 1) commands.computeBarrier();  // level m reads level m - 1, written just before
    shader::AoConstants c = params.constants;
    c.mipLevel = m;
    const MipRect& level = params.atlas.levels[static_cast<std::size_t>(m)];
    commands.dispatch(pipeline_, resources, pushConstantBytes(c), aoGroupsFor(level.width),
                      aoGroupsFor(level.height));
  }
}

}  // namespace fxt
