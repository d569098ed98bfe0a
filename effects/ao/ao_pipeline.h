// What the AO passes share on the GPU: one pipeline per pass, compiled from its shader at run
// time and specialized for the settings' variant, the push constants of one dispatch, and the
// workgroup count.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "effects/ao/ao_params.h"
#include "effects/vulkan/compute_pipeline.h"
#include "effects/vulkan/glsl_compiler.h"
#include "effects/vulkan/vulkan_context.h"

namespace fxt {

// Compiles `shader` (relative to the compiler's shader folder) and builds its pipeline with
// `bindings` (binding i of set 0) and the variant's specialization constants.
[[nodiscard]] vk::ComputePipeline makeAoPipeline(const vk::VulkanContext& context,
                                                 const vk::GlslCompiler& compiler,
                                                 const char* shader,
                                                 std::vector<vk::DescriptorKind> bindings,
                                                 const AoVariant& variant);

// The bytes of one dispatch's push constants (a pass's copy of params.constants).
[[nodiscard]] inline std::span<const std::byte> pushConstantBytes(const shader::AoConstants& constants) {
  return std::as_bytes(std::span(&constants, 1));
}

// Workgroups to cover n invocations with FXT_AO_GROUP_SIZE per group.
[[nodiscard]] inline std::uint32_t aoGroupsFor(int n) {
  return static_cast<std::uint32_t>((n + FXT_AO_GROUP_SIZE - 1) / FXT_AO_GROUP_SIZE);
}

}  // namespace fxt
