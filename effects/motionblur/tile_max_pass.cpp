#include "effects/motionblur/tile_max_pass.h"

#include "effects/motionblur/motion_blur_pipeline.h"

namespace fxt {

TileMaxPass::TileMaxPass(const vk::VulkanContext& context, const vk::GlslCompiler& compiler,
                         const MotionBlurVariant& variant)
    : pipeline_(makeMotionBlurPipeline(context, compiler, kShader, 2, variant)) {}

void TileMaxPass::record(vk::CommandRecorder& commands, const vk::GpuImage& packed,
                         const vk::GpuImage& tileMax, const MotionBlurParams& params) const {
  const vk::Resource resources[] = {&packed, &tileMax};
  // One invocation per tile.
  const auto& c = params.constants;
  commands.dispatch(pipeline_, resources, pushConstantBytes(params), groupsFor(c.tilesX),
                    groupsFor(c.tilesY));
}

}  // namespace fxt
