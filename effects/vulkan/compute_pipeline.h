// A compute pipeline from SPIR-V: its descriptor set layout (set 0, one binding per resource),
// push-constant range and specialization constants, built through the context's pipeline cache
// once per definition and process (VulkanContext::pipelines).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "effects/vulkan/pipeline_memo.h"
#include "effects/vulkan/vk_handle.h"

namespace fxt::vk {

class VulkanContext;

enum class DescriptorKind { StorageImage, StorageBuffer, UniformBuffer };

[[nodiscard]] VkDescriptorType descriptorType(DescriptorKind kind);

// Values for a shader's layout(constant_id = N) constants; ids the shader lacks are ignored.
class SpecializationConstants {
 public:
  // Its entries and values as bytes: a part of a pipeline's identity.
  [[nodiscard]] std::string bytes() const;
  SpecializationConstants& set(std::uint32_t id, std::int32_t value);
  SpecializationConstants& set(std::uint32_t id, float value);
  SpecializationConstants& set(std::uint32_t id, bool value);  // as a VkBool32

  // Points into this object: keep it alive until the pipeline is created.
  [[nodiscard]] VkSpecializationInfo info() const;

 private:
  void add(std::uint32_t id, const void* value, std::size_t bytes);
  std::vector<VkSpecializationMapEntry> entries_;
  std::vector<std::byte> data_;
};

struct ComputePipelineDesc {
  std::string name;                      // names the pipeline in errors and timings
  std::span<const std::uint32_t> spirv;  // a compute shader with entry point "main"
  std::vector<DescriptorKind> bindings;  // binding i of set 0
  std::uint32_t pushConstantBytes = 0;   // 0: none
  SpecializationConstants specialization;
};

class ComputePipeline {
 public:
  ComputePipeline(const VulkanContext& context, const ComputePipelineDesc& desc);

  [[nodiscard]] VkPipeline handle() const { return objects_->pipeline.get(); }
  [[nodiscard]] VkPipelineLayout layout() const { return objects_->layout.get(); }
  [[nodiscard]] VkDescriptorSetLayout setLayout() const { return objects_->setLayout.get(); }
  [[nodiscard]] const std::vector<DescriptorKind>& bindings() const { return bindings_; }
  [[nodiscard]] std::uint32_t pushConstantBytes() const { return pushConstantBytes_; }
  [[nodiscard]] const std::string& name() const { return name_; }

 private:
  std::string name_;
  std::vector<DescriptorKind> bindings_;
  std::uint32_t pushConstantBytes_;
  std::shared_ptr<const PipelineMemo::Objects> objects_;
};

}  // namespace fxt::vk
