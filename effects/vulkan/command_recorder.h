// Records one submission of compute work: uploads through staging buffers, dispatches with their
// descriptor sets and push constants, the barriers between them, and downloads; then submits it
// and waits. Staging buffers (taken from the context's pool, given back at the end) and
// descriptor pools live as long as the recorder.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "effects/vulkan/compute_pipeline.h"
#include "effects/vulkan/gpu_buffer.h"
#include "effects/vulkan/gpu_image.h"
#include "effects/vulkan/vk_handle.h"

namespace fxt::vk {

class TimestampPool;
class VulkanContext;

// What a dispatch binds at binding i of set 0.
using Resource = std::variant<const GpuImage*, const GpuBuffer*>;

// A download's ticket: its bytes are readable from the recorder after submitAndWait().
struct Readback {
  std::size_t index = 0;
};

class CommandRecorder {
 public:
  explicit CommandRecorder(const VulkanContext& context);
  CommandRecorder(const CommandRecorder&) = delete;
  CommandRecorder& operator=(const CommandRecorder&) = delete;
  ~CommandRecorder();

  [[nodiscard]] VkCommandBuffer handle() const { return commands_.get(); }

  // Fills the whole image with `texels` (tightly packed rows, top row first) and leaves it in
  // GENERAL layout, readable by the compute shaders recorded after it.
  void upload(GpuImage& image, std::span<const std::byte> texels);
  void upload(GpuBuffer& buffer, std::span<const std::byte> bytes);
  // An image the shaders write before anything reads it: GENERAL, every channel of every texel
  // kUnwrittenBits (output_check.h), so that a texel no dispatch writes is found after read-back.
  // The fill is a buffer fill and a copy, bit-exact on any device (a clear would go through the
  // format's float conversion, which may change a NaN's payload).
  void prepareForCompute(GpuImage& image);

  // Binds `resources` in binding order (they must match the pipeline's bindings), pushes
  // `pushConstants` (the pipeline's size exactly) and dispatches `groups` workgroups. Throws
  // fxt::Error when a group count exceeds the device's maxComputeWorkGroupCount.
  void dispatch(const ComputePipeline& pipeline, std::span<const Resource> resources,
                std::span<const std::byte> pushConstants, std::uint32_t groupsX,
                std::uint32_t groupsY, std::uint32_t groupsZ = 1);
  // Makes everything earlier dispatches wrote visible to the dispatches recorded after it.
  void computeBarrier();

  [[nodiscard]] Readback download(const GpuImage& image);
  [[nodiscard]] Readback download(const GpuBuffer& buffer);

  // Ends recording, submits, waits. Once only. A submission still running after the shader
  // timeout (shader_timeout.h) ends the process with exit code 2, naming the pass `timestamps`
  // (when given) saw start but not finish, and every shader the submission runs.
  void submitAndWait(const TimestampPool* timestamps = nullptr);
  // The bytes of a download, valid until the recorder is destroyed.
  [[nodiscard]] std::span<const std::byte> read(Readback readback) const;

 private:
  GpuBuffer& stage(std::span<const std::byte> bytes);
  GpuBuffer& readbackBuffer(VkDeviceSize bytes);
  GpuBuffer& pooled(VkDeviceSize bytes, VkBufferUsageFlags usage, BufferMemory memory);
  const GpuBuffer& unwrittenFill(VkDeviceSize bytes);
  VkDescriptorSet allocateSet(VkDescriptorSetLayout layout);
  void requireRecording() const;

  const VulkanContext& context_;
  UniqueCommandBuffer commands_;
  std::vector<std::unique_ptr<GpuBuffer>> staging_;
  struct Download {
    const GpuBuffer* buffer;
    std::size_t bytes;  // of the buffer, which may be larger (it comes from the pool)
  };
  std::vector<Download> readbacks_;
  const GpuBuffer* fill_ = nullptr;  // kUnwrittenBits, the largest size asked for so far
  std::vector<std::string> shaders_;  // every pipeline dispatched, in first-dispatch order
  std::vector<UniqueDescriptorPool> pools_;
  bool submitted_ = false;
};

}  // namespace fxt::vk
