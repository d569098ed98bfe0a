// Pass 2 of 4 on the GPU: the longest velocity of each tileSize x tileSize tile
// (shaders/motionblur/tile_max.comp). packed (rgba32f) -> tile max (rg32f, px, tilesX x tilesY).
#pragma once

#include "effects/motionblur/motion_blur_params.h"
#include "effects/vulkan/command_recorder.h"
#include "effects/vulkan/compute_pipeline.h"
#include "effects/vulkan/glsl_compiler.h"
#include "effects/vulkan/vulkan_context.h"

namespace fxt {

class TileMaxPass {
 public:
  static constexpr const char* kShader = "motionblur/tile_max.comp";
  static constexpr const char* kName = "tile-max";

  TileMaxPass(const vk::VulkanContext& context, const vk::GlslCompiler& compiler,
              const MotionBlurVariant& variant);

  // Records the dispatch; the inputs must be written and barriered, the output prepared.
  void record(vk::CommandRecorder& commands, const vk::GpuImage& packed,
              const vk::GpuImage& tileMax, const MotionBlurParams& params) const;

 private:
  vk::ComputePipeline pipeline_;
};

}  // namespace fxt
