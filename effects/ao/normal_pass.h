// Pass 2 of the AO on the GPU: each pixel's unit camera-space normal, from the G-buffer (decoded
// from float or 8-bit octahedral, shaders/ao/normals_decode.comp) or derived from the
// camera-space z (shaders/ao/normals_from_depth.comp), per the variant's normal source.
// G-buffer normals (rgba32f) or the depth mip atlas (r32f, level 0) -> normals (rgba32f, xyz).
#pragma once

#include "effects/ao/ao_params.h"
#include "effects/vulkan/command_recorder.h"
#include "effects/vulkan/compute_pipeline.h"
#include "effects/vulkan/glsl_compiler.h"
#include "effects/vulkan/vulkan_context.h"

namespace fxt {

class NormalPass {
 public:
  static constexpr const char* kDecodeShader = "ao/normals_decode.comp";
  static constexpr const char* kFromDepthShader = "ao/normals_from_depth.comp";
  static constexpr const char* kName = "normals";

  NormalPass(const vk::VulkanContext& context, const vk::GlslCompiler& compiler,
             const AoVariant& variant);

  // Records the dispatch. `source` is the stored G-buffer normal image for NormalSource::GBuffer,
  // the depth mip atlas (after the camera-space-z pass) for NormalSource::Depth; it must be
  // written and barriered, `normals` prepared.
  void record(vk::CommandRecorder& commands, const vk::GpuImage& source, const vk::GpuImage& normals,
              const AoEffectParams& params) const;

 private:
  vk::ComputePipeline pipeline_;
};

}  // namespace fxt
