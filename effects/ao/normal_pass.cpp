#include "effects/ao/normal_pass.h"

#include "effects/ao/ao_pipeline.h"

namespace fxt {

NormalPass::NormalPass(const vk::VulkanContext& context, const vk::GlslCompiler& compiler,
                       const AoVariant& variant)
    : pipeline_(makeAoPipeline(
          context, compiler,
          variant.normalSource == NormalSource::GBuffer ? kDecodeShader : kFromDepthShader,
          {vk::DescriptorKind::StorageImage, vk::DescriptorKind::StorageImage}, variant)) {}

void NormalPass::record(vk::CommandRecorder& commands, const vk::GpuImage& source,
                        const vk::GpuImage& normals, const AoEffectParams& params) const {
  const vk::Resource resources[] = {&source, &normals};
  const auto& c = params.constants;
  commands.dispatch(pipeline_, resources, pushConstantBytes(c), aoGroupsFor(c.width),
                    aoGroupsFor(c.height));
}

}  // namespace fxt
