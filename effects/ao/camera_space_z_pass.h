// Pass 1 of the AO on the GPU: camera-space z from the depth image, with the optional D24 / D32F
// / reversed-z linearization (shaders/ao/camera_space_z.comp).
// depth (r32f: linear, or device depth) -> level 0 of the depth mip atlas (r32f, camera-space z).
#pragma once

#include "effects/ao/ao_params.h"
#include "effects/vulkan/command_recorder.h"
#include "effects/vulkan/compute_pipeline.h"
#include "effects/vulkan/glsl_compiler.h"
#include "effects/vulkan/vulkan_context.h"

namespace fxt {

class CameraSpaceZPass {
 public:
  static constexpr const char* kShader = "ao/camera_space_z.comp";
  static constexpr const char* kName = "camera-space-z";

  CameraSpaceZPass(const vk::VulkanContext& context, const vk::GlslCompiler& compiler,
                   const AoVariant& variant);

  // Records the dispatch; the input must be uploaded, the atlas prepared.
  void record(vk::CommandRecorder& commands, const vk::GpuImage& depth, const vk::GpuImage& atlas,
              const AoEffectParams& params) const;

 private:
  vk::ComputePipeline pipeline_;
};

}  // namespace fxt
