#include "effects/ao/ao_gather_pass.h"

#include "effects/ao/ao_pipeline.h"

namespace fxt {

AoGatherPass::AoGatherPass(const vk::VulkanContext& context, const vk::GlslCompiler& compiler,
                           const AoVariant& variant)
    : pipeline_(makeAoPipeline(context, compiler, kShader,
                               {vk::DescriptorKind::StorageImage, vk::DescriptorKind::StorageImage,
                                vk::DescriptorKind::StorageBuffer, vk::DescriptorKind::StorageImage},
                               variant)) {}

void AoGatherPass::record(vk::CommandRecorder& commands, const vk::GpuImage& atlas,
                          const vk::GpuImage& normals, const vk::GpuBuffer& tables,
                          const vk::GpuImage& packed, const AoEffectParams& params) const {
  const vk::Resource resources[] = {&atlas, &normals, &tables, &packed};
  const auto& c = params.constants;
  commands.dispatch(pipeline_, resources, pushConstantBytes(c), aoGroupsFor(c.width),
                    aoGroupsFor(c.height));
}

}  // namespace fxt
