#include "effects/vulkan/command_recorder.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>

#include "core/error.h"
#include "effects/vulkan/output_check.h"
#include "effects/vulkan/timestamp_pool.h"
#include "effects/vulkan/vk_result.h"
#include "effects/vulkan/vk_struct.h"
#include "effects/vulkan/vulkan_context.h"

namespace fxt::vk {

namespace {

// Sized for a handful of multi-pass effects per submission; another pool is added when full.
constexpr std::uint32_t kSetsPerPool = 32;
constexpr std::uint32_t kDescriptorsPerPool = 128;

void memoryBarrier(VkCommandBuffer commands, VkPipelineStageFlags2 srcStage,
                   VkAccessFlags2 srcAccess, VkPipelineStageFlags2 dstStage,
                   VkAccessFlags2 dstAccess) {
  auto barrier = vkStruct<VkMemoryBarrier2>(VK_STRUCTURE_TYPE_MEMORY_BARRIER_2);
  barrier.srcStageMask = srcStage;
  barrier.srcAccessMask = srcAccess;
  barrier.dstStageMask = dstStage;
  barrier.dstAccessMask = dstAccess;
  auto dependency = vkStruct<VkDependencyInfo>(VK_STRUCTURE_TYPE_DEPENDENCY_INFO);
  dependency.memoryBarrierCount = 1;
  dependency.pMemoryBarriers = &barrier;
  vkCmdPipelineBarrier2(commands, &dependency);
}

void imageBarrier(VkCommandBuffer commands, GpuImage& image, VkImageLayout newLayout,
                  VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                  VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess) {
  auto barrier = vkStruct<VkImageMemoryBarrier2>(VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2);
  barrier.srcStageMask = srcStage;
  barrier.srcAccessMask = srcAccess;
  barrier.dstStageMask = dstStage;
  barrier.dstAccessMask = dstAccess;
  barrier.oldLayout = image.layout();
  barrier.newLayout = newLayout;
  barrier.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  barrier.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  barrier.image = image.handle();
  barrier.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  auto dependency = vkStruct<VkDependencyInfo>(VK_STRUCTURE_TYPE_DEPENDENCY_INFO);
  dependency.imageMemoryBarrierCount = 1;
  dependency.pImageMemoryBarriers = &barrier;
  vkCmdPipelineBarrier2(commands, &dependency);
  image.setLayout(newLayout);
}

VkBufferImageCopy wholeImage(const GpuImage& image) {
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {static_cast<std::uint32_t>(image.width()),
                        static_cast<std::uint32_t>(image.height()), 1};
  return region;  // bufferRowLength 0: rows are tightly packed
}

// Every staging buffer can go either way, so that the pool can hand any of them out again.
constexpr VkBufferUsageFlags kStagingUsage =
    VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;

// Earlier shader work on an image that is about to be copied over or out of.
constexpr VkPipelineStageFlags2 kShaderStage = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
constexpr VkAccessFlags2 kShaderAccess =
    VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;

}  // namespace

CommandRecorder::CommandRecorder(const VulkanContext& context)
    : context_(context), commands_(context.allocateCommandBuffer()) {
  auto begin = vkStruct<VkCommandBufferBeginInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO);
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  FXT_VK_CHECK(vkBeginCommandBuffer(commands_.get(), &begin));
}

CommandRecorder::~CommandRecorder() {
  // Unsubmitted commands never ran and submitted ones have finished: the device is done with
  // every buffer. (A submission that did not finish ended the process in submitAndWait.)
  for (auto& buffer : staging_) context_.buffers().give(std::move(buffer));
}

GpuBuffer& CommandRecorder::pooled(VkDeviceSize bytes, VkBufferUsageFlags usage,
                                   BufferMemory memory) {
  staging_.push_back(context_.buffers().take(bytes, usage, memory));
  return *staging_.back();
}

void CommandRecorder::requireRecording() const {
  FXT_CHECK_MSG(!submitted_, "CommandRecorder used after submitAndWait()");
}

GpuBuffer& CommandRecorder::stage(std::span<const std::byte> bytes) {
  GpuBuffer& buffer = pooled(bytes.size(), kStagingUsage, BufferMemory::Staging);
  std::memcpy(buffer.mapped().data(), bytes.data(), bytes.size());
  return buffer;
}

GpuBuffer& CommandRecorder::readbackBuffer(VkDeviceSize bytes) {
  GpuBuffer& buffer = pooled(bytes, kStagingUsage, BufferMemory::Staging);
  readbacks_.push_back({&buffer, static_cast<std::size_t>(bytes)});
  return buffer;
}

void CommandRecorder::upload(GpuImage& image, std::span<const std::byte> texels) {
  requireRecording();
  FXT_CHECK_EQ(texels.size(), image.byteSize());
  const GpuBuffer& source = stage(texels);
  // The copy must wait for any shader still using the image, and needs it in transfer layout.
  imageBarrier(commands_.get(), image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, kShaderStage,
               kShaderAccess, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
  const VkBufferImageCopy region = wholeImage(image);
  vkCmdCopyBufferToImage(commands_.get(), source.handle(), image.handle(),
                         VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
  // Shaders recorded later read what the copy wrote, in the layout storage images use.
  imageBarrier(commands_.get(), image, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COPY_BIT,
               VK_ACCESS_2_TRANSFER_WRITE_BIT, kShaderStage, kShaderAccess);
}

void CommandRecorder::upload(GpuBuffer& buffer, std::span<const std::byte> bytes) {
  requireRecording();
  FXT_CHECK_LE(bytes.size(), buffer.size());
  const GpuBuffer& source = stage(bytes);
  // The copy must not overwrite what earlier shaders are still reading or writing.
  memoryBarrier(commands_.get(), kShaderStage, kShaderAccess, VK_PIPELINE_STAGE_2_COPY_BIT,
                VK_ACCESS_2_TRANSFER_WRITE_BIT);
  const VkBufferCopy region{0, 0, bytes.size()};
  vkCmdCopyBuffer(commands_.get(), source.handle(), buffer.handle(), 1, &region);
  // Shaders recorded later read what the copy wrote.
  memoryBarrier(commands_.get(), VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                kShaderStage, VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_UNIFORM_READ_BIT);
}

const GpuBuffer& CommandRecorder::unwrittenFill(VkDeviceSize bytes) {
  if (fill_ && fill_->size() >= bytes) return *fill_;
  fill_ = &pooled(bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                  BufferMemory::DeviceLocal);
  // Filled anew: a buffer from the pool holds what its last user left.
  vkCmdFillBuffer(commands_.get(), fill_->handle(), 0, VK_WHOLE_SIZE, kUnwrittenBits);
  // The copies into the images read what the fill wrote.
  memoryBarrier(commands_.get(), VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
  return *fill_;
}

void CommandRecorder::prepareForCompute(GpuImage& image) {
  requireRecording();
  const GpuBuffer& fill = unwrittenFill(image.byteSize());
  // Old contents are overwritten: the copy waits for any shader still using the image, and needs
  // it in transfer layout.
  imageBarrier(commands_.get(), image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, kShaderStage,
               kShaderAccess, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
  const VkBufferImageCopy region = wholeImage(image);
  vkCmdCopyBufferToImage(commands_.get(), fill.handle(), image.handle(),
                         VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
  // Shaders recorded later write over the fill (and may read it), in the layout storage images use.
  imageBarrier(commands_.get(), image, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COPY_BIT,
               VK_ACCESS_2_TRANSFER_WRITE_BIT, kShaderStage, kShaderAccess);
}

VkDescriptorSet CommandRecorder::allocateSet(VkDescriptorSetLayout layout) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (!pools_.empty()) {
      auto info =
          vkStruct<VkDescriptorSetAllocateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO);
      info.descriptorPool = pools_.back().get();
      info.descriptorSetCount = 1;
      info.pSetLayouts = &layout;
      VkDescriptorSet set = VK_NULL_HANDLE;
      const VkResult r = vkAllocateDescriptorSets(context_.device(), &info, &set);
      if (r == VK_SUCCESS) return set;
      if (r != VK_ERROR_OUT_OF_POOL_MEMORY && r != VK_ERROR_FRAGMENTED_POOL) {
        check(r, "vkAllocateDescriptorSets");
      }
    }
    const VkDescriptorPoolSize sizes[] = {
        {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, kDescriptorsPerPool},
        {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kDescriptorsPerPool},
        {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, kDescriptorsPerPool},
    };
    auto poolInfo =
        vkStruct<VkDescriptorPoolCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO);
    poolInfo.maxSets = kSetsPerPool;
    poolInfo.poolSizeCount = 3;
    poolInfo.pPoolSizes = sizes;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    FXT_VK_CHECK(vkCreateDescriptorPool(context_.device(), &poolInfo, nullptr, &pool));
    pools_.emplace_back(context_.device(), pool);
  }
  FXT_CHECK_MSG(false, "a fresh descriptor pool could not hold one set");
  return VK_NULL_HANDLE;
}

void CommandRecorder::dispatch(const ComputePipeline& pipeline, std::span<const Resource> resources,
                               std::span<const std::byte> pushConstants, std::uint32_t groupsX,
                               std::uint32_t groupsY, std::uint32_t groupsZ) {
  requireRecording();
  const auto& kinds = pipeline.bindings();
  FXT_CHECK_MSG(resources.size() == kinds.size(), "pipeline {}: {} resources for {} bindings",
                pipeline.name(), resources.size(), kinds.size());
  FXT_CHECK_MSG(pushConstants.size() == pipeline.pushConstantBytes(),
                "pipeline {}: {} push-constant bytes, it declares {}", pipeline.name(),
                pushConstants.size(), pipeline.pushConstantBytes());

  const auto& limit = context_.limits().maxComputeWorkGroupCount;
  if (groupsX > limit[0] || groupsY > limit[1] || groupsZ > limit[2]) {
    throw makeError(
        "pipeline {}: {} x {} x {} workgroups, more than the Vulkan device {} allows "
        "(maxComputeWorkGroupCount {} x {} x {})",
        pipeline.name(), groupsX, groupsY, groupsZ, context_.info().name, limit[0], limit[1],
        limit[2]);
  }
  if (std::find(shaders_.begin(), shaders_.end(), pipeline.name()) == shaders_.end()) {
    shaders_.push_back(pipeline.name());
  }

  const VkDescriptorSet set = allocateSet(pipeline.setLayout());
  std::vector<VkDescriptorImageInfo> images(resources.size());
  std::vector<VkDescriptorBufferInfo> buffers(resources.size());
  std::vector<VkWriteDescriptorSet> writes;
  for (std::size_t i = 0; i < resources.size(); ++i) {
    auto w = vkStruct<VkWriteDescriptorSet>(VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET);
    w.dstSet = set;
    w.dstBinding = static_cast<std::uint32_t>(i);
    w.descriptorCount = 1;
    w.descriptorType = descriptorType(kinds[i]);
    if (const auto* image = std::get_if<const GpuImage*>(&resources[i])) {
      FXT_CHECK_MSG(kinds[i] == DescriptorKind::StorageImage,
                    "pipeline {}: binding {} is not an image", pipeline.name(), i);
      FXT_CHECK_MSG((*image)->layout() == VK_IMAGE_LAYOUT_GENERAL,
                    "pipeline {}: binding {} is not prepared for compute (upload or "
                    "prepareForCompute first)",
                    pipeline.name(), i);
      images[i] = {VK_NULL_HANDLE, (*image)->view(), VK_IMAGE_LAYOUT_GENERAL};
      w.pImageInfo = &images[i];
    } else {
      const GpuBuffer* buffer = std::get<const GpuBuffer*>(resources[i]);
      FXT_CHECK_MSG(kinds[i] != DescriptorKind::StorageImage,
                    "pipeline {}: binding {} is not a buffer", pipeline.name(), i);
      buffers[i] = {buffer->handle(), 0, VK_WHOLE_SIZE};
      w.pBufferInfo = &buffers[i];
    }
    writes.push_back(w);
  }
  vkUpdateDescriptorSets(context_.device(), static_cast<std::uint32_t>(writes.size()),
                         writes.data(), 0, nullptr);

  const VkCommandBuffer c = commands_.get();
  vkCmdBindPipeline(c, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.handle());
  vkCmdBindDescriptorSets(c, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.layout(), 0, 1, &set, 0,
                          nullptr);
  if (!pushConstants.empty()) {
    vkCmdPushConstants(c, pipeline.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0,
                       static_cast<std::uint32_t>(pushConstants.size()), pushConstants.data());
  }
  vkCmdDispatch(c, groupsX, groupsY, groupsZ);
}

void CommandRecorder::computeBarrier() {
  requireRecording();
  // A pass reads what the previous one wrote (images stay in GENERAL, so no layout change).
  memoryBarrier(commands_.get(), kShaderStage, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, kShaderStage,
                VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
}

Readback CommandRecorder::download(const GpuImage& image) {
  requireRecording();
  FXT_CHECK_MSG(image.layout() == VK_IMAGE_LAYOUT_GENERAL, "download of an image never written");
  GpuBuffer& target = readbackBuffer(image.byteSize());
  // The copy reads what the shaders wrote.
  memoryBarrier(commands_.get(), kShaderStage, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
  const VkBufferImageCopy region = wholeImage(image);
  vkCmdCopyImageToBuffer(commands_.get(), image.handle(), VK_IMAGE_LAYOUT_GENERAL, target.handle(),
                         1, &region);
  return {readbacks_.size() - 1};
}

Readback CommandRecorder::download(const GpuBuffer& buffer) {
  requireRecording();
  GpuBuffer& target = readbackBuffer(buffer.size());
  // The copy reads what the shaders wrote.
  memoryBarrier(commands_.get(), kShaderStage, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
  const VkBufferCopy region{0, 0, buffer.size()};
  vkCmdCopyBuffer(commands_.get(), buffer.handle(), target.handle(), 1, &region);
  return {readbacks_.size() - 1};
}

void CommandRecorder::submitAndWait(const TimestampPool* timestamps) {
  requireRecording();
  if (!readbacks_.empty()) {
    // The host reads the downloads once the fence signals.
    memoryBarrier(commands_.get(), VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
  }
  FXT_VK_CHECK(vkEndCommandBuffer(commands_.get()));
  submitted_ = true;
  context_.submitAndWait(commands_.get(), [this, timestamps] {
    const std::string shaders =
        shaders_.empty() ? std::string("no shader") : fmt::format("{}", fmt::join(shaders_, ", "));
    const auto pass = timestamps ? timestamps->unfinishedPass() : std::nullopt;
    return pass ? fmt::format("shader pass '{}' (of a submission running {})", *pass, shaders)
                : fmt::format("a submission running {}", shaders);
  });
}

std::span<const std::byte> CommandRecorder::read(Readback readback) const {
  FXT_CHECK_MSG(submitted_, "CommandRecorder::read() before submitAndWait()");
  FXT_CHECK_LT(readback.index, readbacks_.size());
  const Download& d = readbacks_[readback.index];
  return d.buffer->mapped().first(d.bytes);
}

}  // namespace fxt::vk
