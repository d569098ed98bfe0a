#include "effects/vulkan/compute_pipeline.h"

#include <fmt/format.h>

#include "core/error.h"
#include "effects/vulkan/shader_timeout.h"
#include "effects/vulkan/vk_result.h"
#include "effects/vulkan/vk_struct.h"
#include "effects/vulkan/vulkan_context.h"

namespace fxt::vk {

VkDescriptorType descriptorType(DescriptorKind kind) {
  switch (kind) {
    case DescriptorKind::StorageImage:
      return VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
    case DescriptorKind::StorageBuffer:
      return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    case DescriptorKind::UniformBuffer:
      return VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
  }
  FXT_CHECK_MSG(false, "unknown DescriptorKind {}", static_cast<int>(kind));
  return VK_DESCRIPTOR_TYPE_MAX_ENUM;
}

void SpecializationConstants::add(std::uint32_t id, const void* value, std::size_t bytes) {
  for (const auto& e : entries_) FXT_CHECK_MSG(e.constantID != id, "constant_id {} set twice", id);
  entries_.push_back({id, static_cast<std::uint32_t>(data_.size()), bytes});
  const auto* begin = static_cast<const std::byte*>(value);
  data_.insert(data_.end(), begin, begin + bytes);
}

SpecializationConstants& SpecializationConstants::set(std::uint32_t id, std::int32_t value) {
  add(id, &value, sizeof(value));
  return *this;
}

SpecializationConstants& SpecializationConstants::set(std::uint32_t id, float value) {
  add(id, &value, sizeof(value));
  return *this;
}

SpecializationConstants& SpecializationConstants::set(std::uint32_t id, bool value) {
  const VkBool32 b = value ? VK_TRUE : VK_FALSE;
  add(id, &b, sizeof(b));
  return *this;
}

std::string SpecializationConstants::bytes() const {
  std::string out;
  for (const VkSpecializationMapEntry& e : entries_) {
    out.append(reinterpret_cast<const char*>(&e.constantID), sizeof e.constantID);
    out.append(reinterpret_cast<const char*>(&e.offset), sizeof e.offset);
    const auto size = static_cast<std::uint32_t>(e.size);
    out.append(reinterpret_cast<const char*>(&size), sizeof size);
  }
  out.append(reinterpret_cast<const char*>(data_.data()), data_.size());
  return out;
}

VkSpecializationInfo SpecializationConstants::info() const {
  VkSpecializationInfo info{};
  info.mapEntryCount = static_cast<std::uint32_t>(entries_.size());
  info.pMapEntries = entries_.data();
  info.dataSize = data_.size();
  info.pData = data_.data();
  return info;
}

namespace {

// Everything that defines a pipeline, as bytes (not its name: two passes of one definition
// share the compiled code).
std::string identity(const ComputePipelineDesc& desc) {
  std::string key;
  auto append = [&key](const void* data, std::size_t bytes) {
    key.append(static_cast<const char*>(data), bytes);
  };
  append(&desc.pushConstantBytes, sizeof desc.pushConstantBytes);
  const auto bindings = static_cast<std::uint32_t>(desc.bindings.size());
  append(&bindings, sizeof bindings);
  for (const DescriptorKind kind : desc.bindings) append(&kind, sizeof kind);
  const std::string specialization = desc.specialization.bytes();
  const auto specializationBytes = static_cast<std::uint32_t>(specialization.size());
  append(&specializationBytes, sizeof specializationBytes);
  key += specialization;
  append(desc.spirv.data(), desc.spirv.size_bytes());
  return key;
}

PipelineMemo::Objects make(const VulkanContext& context, const ComputePipelineDesc& desc) {
  const VkDevice device = context.device();
  std::vector<VkDescriptorSetLayoutBinding> bindings;
  for (std::size_t i = 0; i < desc.bindings.size(); ++i) {
    VkDescriptorSetLayoutBinding b{};
    b.binding = static_cast<std::uint32_t>(i);
    b.descriptorType = descriptorType(desc.bindings[i]);
    b.descriptorCount = 1;
    b.stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
    bindings.push_back(b);
  }
  auto setInfo = vkStruct<VkDescriptorSetLayoutCreateInfo>(
      VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO);
  setInfo.bindingCount = static_cast<std::uint32_t>(bindings.size());
  setInfo.pBindings = bindings.data();
  VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
  FXT_VK_CHECK(vkCreateDescriptorSetLayout(device, &setInfo, nullptr, &setLayout));
  PipelineMemo::Objects objects;
  objects.setLayout = UniqueDescriptorSetLayout(device, setLayout);

  VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, desc.pushConstantBytes};
  auto layoutInfo =
      vkStruct<VkPipelineLayoutCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO);
  layoutInfo.setLayoutCount = 1;
  layoutInfo.pSetLayouts = &setLayout;
  layoutInfo.pushConstantRangeCount = desc.pushConstantBytes > 0 ? 1 : 0;
  layoutInfo.pPushConstantRanges = &range;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  FXT_VK_CHECK(vkCreatePipelineLayout(device, &layoutInfo, nullptr, &layout));
  objects.layout = UniquePipelineLayout(device, layout);

  auto moduleInfo = vkStruct<VkShaderModuleCreateInfo>(VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO);
  moduleInfo.codeSize = desc.spirv.size_bytes();
  moduleInfo.pCode = desc.spirv.data();
  VkShaderModule module = VK_NULL_HANDLE;
  FXT_VK_CHECK(vkCreateShaderModule(device, &moduleInfo, nullptr, &module));
  const UniqueShaderModule ownedModule(device, module);  // only needed until the pipeline exists

  const VkSpecializationInfo specialization = desc.specialization.info();
  auto pipelineInfo =
      vkStruct<VkComputePipelineCreateInfo>(VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO);
  pipelineInfo.stage = vkStruct<VkPipelineShaderStageCreateInfo>(
      VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO);
  pipelineInfo.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  pipelineInfo.stage.module = module;
  pipelineInfo.stage.pName = "main";
  pipelineInfo.stage.pSpecializationInfo = &specialization;
  pipelineInfo.layout = layout;
  VkPipeline pipeline = VK_NULL_HANDLE;
  VkResult r = VK_SUCCESS;
  {
    // The driver compiles the shader here (lavapipe: partly at the first dispatch, which the
    // submission's wait bounds) and cannot be interrupted.
    const Watchdog watchdog(context.shaderTimeout(),
                            fmt::format("vkCreateComputePipelines for shader {}", desc.name));
    r = vkCreateComputePipelines(device, context.pipelineCache(), 1, &pipelineInfo, nullptr,
                                 &pipeline);
  }
  if (r != VK_SUCCESS)
    throw makeError("pipeline {}: vkCreateComputePipelines failed: {}", desc.name, resultName(r));
  objects.pipeline = UniquePipeline(device, pipeline);
  return objects;
}

}  // namespace

ComputePipeline::ComputePipeline(const VulkanContext& context, const ComputePipelineDesc& desc)
    : name_(desc.name), bindings_(desc.bindings), pushConstantBytes_(desc.pushConstantBytes) {
  if (desc.pushConstantBytes > context.limits().maxPushConstantsSize) {
    throw makeError("pipeline {}: {} bytes of push constants, the device allows {}", desc.name,
                    desc.pushConstantBytes, context.limits().maxPushConstantsSize);
  }
  FXT_CHECK_MSG(!desc.spirv.empty(), "pipeline {}: no SPIR-V", desc.name);
  objects_ = context.pipelines().find(identity(desc), [&] { return make(context, desc); });
}

}  // namespace fxt::vk
