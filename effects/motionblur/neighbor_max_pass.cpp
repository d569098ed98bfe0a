#include "effects/motionblur/neighbor_max_pass.h"

#include "effects/motionblur/motion_blur_pipeline.h"

namespace fxt {

NeighborMaxPass::NeighborMaxPass(const vk::VulkanContext& context, const vk::GlslCompiler& compiler,
                                 const MotionBlurVariant& variant)
    : pipeline_(makeMotionBlurPipeline(context, compiler, kShader, 2, variant)) {}

void NeighborMaxPass::record(vk::CommandRecorder& commands, const vk::GpuImage& tileMax,
                             const vk::GpuImage& neighborMax,
                             const MotionBlurParams& params) const {
  const vk::Resource resources[] = {&tileMax, &neighborMax};
  // One invocation per tile.
  const auto& c = params.constants;
  commands.dispatch(pipeline_, resources, pushConstantBytes(params), groupsFor(c.tilesX),
                    groupsFor(c.tilesY));
}

}  // namespace fxt
