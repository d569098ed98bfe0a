// What the four motion-blur passes share on the GPU: one pipeline per pass, compiled from its
// shader at run time and specialized for the settings' variant, and the same push constants.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "effects/motionblur/motion_blur_params.h"
#include "effects/vulkan/compute_pipeline.h"
#include "effects/vulkan/glsl_compiler.h"
#include "effects/vulkan/vulkan_context.h"

namespace fxt {

// Compiles `shader` (relative to the compiler's shader folder) and builds its pipeline with
// `storageImages` storage-image bindings and the variant's specialization constants.
[[nodiscard]] vk::ComputePipeline makeMotionBlurPipeline(const vk::VulkanContext& context,
                                                         const vk::GlslCompiler& compiler,
                                                         const char* shader,
                                                         std::size_t storageImages,
                                                         const MotionBlurVariant& variant);

[[nodiscard]] inline std::span<const std::byte> pushConstantBytes(const MotionBlurParams& params) {
  return std::as_bytes(std::span(&params.constants, 1));
}

// Workgroups along one axis to cover n invocations, FXT_MB_GROUP_SIZE per group.
[[nodiscard]] inline std::uint32_t groupsFor(int n) {
  return static_cast<std::uint32_t>((n + FXT_MB_GROUP_SIZE - 1) / FXT_MB_GROUP_SIZE);
}

}  // namespace fxt
