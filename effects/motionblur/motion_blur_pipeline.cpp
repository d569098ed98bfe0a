#include "effects/motionblur/motion_blur_pipeline.h"

#include <vector>

namespace fxt {

vk::ComputePipeline makeMotionBlurPipeline(const vk::VulkanContext& context,
                                           const vk::GlslCompiler& compiler, const char* shader,
                                           std::size_t storageImages,
                                           const MotionBlurVariant& variant) {
  const vk::CompiledShader compiled = compiler.compile(shader);
  vk::ComputePipelineDesc desc;
  desc.name = shader;
  desc.spirv = compiled.spirv;
  desc.bindings.assign(storageImages, vk::DescriptorKind::StorageImage);
  desc.pushConstantBytes = sizeof(shader::MotionBlurConstants);
  desc.specialization.set(FXT_MB_SPEC_TAPS, static_cast<std::int32_t>(variant.taps))
      .set(FXT_MB_SPEC_JITTER, static_cast<std::int32_t>(variant.jitter))
      .set(FXT_MB_SPEC_ENCODING, static_cast<std::int32_t>(variant.encoding))
      .set(FXT_MB_SPEC_BRANCH, variant.branchOnVelocity)
      .set(FXT_MB_SPEC_ALTERNATE, variant.alternateVelocities);
  return vk::ComputePipeline(context, desc);
}

}  // namespace fxt
