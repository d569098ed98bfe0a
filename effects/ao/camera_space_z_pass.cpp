#include "effects/ao/camera_space_z_pass.h"

#include "effects/ao/ao_pipeline.h"

namespace fxt {

CameraSpaceZPass::CameraSpaceZPass(const vk::VulkanContext& context, const vk::GlslCompiler& compiler,
                                   const AoVariant& variant)
    : pipeline_(makeAoPipeline(context, compiler, kShader,
                               {vk::DescriptorKind::StorageImage, vk::DescriptorKind::StorageImage},
                               variant)) {}

void CameraSpaceZPass::record(vk::CommandRecorder& commands, const vk::GpuImage& depth,
                              const vk::GpuImage& atlas, const AoEffectParams& params) const {
  const vk::Resource resources[] = {&depth, &atlas};
  const auto& c = params.constants;
  commands.dispatch(pipeline_, resources, pushConstantBytes(c), aoGroupsFor(c.width),
                    aoGroupsFor(c.height));
}

}  // namespace fxt
