#include "effects/ao/ao_pipeline.h"

namespace fxt {

vk::ComputePipeline makeAoPipeline(const vk::VulkanContext& context, const vk::GlslCompiler& compiler,
                                   const char* shader, std::vector<vk::DescriptorKind> bindings,
                                   const AoVariant& variant) {
  const vk::CompiledShader compiled = compiler.compile(shader);
  vk::ComputePipelineDesc desc;
  desc.name = shader;
  desc.spirv = compiled.spirv;
  desc.bindings = std::move(bindings);
  desc.pushConstantBytes = sizeof(shader::AoConstants);
  desc.specialization.set(FXT_AO_SPEC_TAPS, static_cast<std::int32_t>(variant.taps))
      .set(FXT_AO_SPEC_MIRRORED, variant.mirrored)
      .set(FXT_AO_SPEC_FALLOFF, static_cast<std::int32_t>(variant.falloff))
      .set(FXT_AO_SPEC_DEPTH_MAPPING, static_cast<std::int32_t>(variant.depthMapping))
      .set(FXT_AO_SPEC_NORMAL_ENCODING, static_cast<std::int32_t>(variant.normalEncoding))
      .set(FXT_AO_SPEC_BLUR_RADIUS, static_cast<std::int32_t>(variant.blurRadius))
      .set(FXT_AO_SPEC_ROTATE, variant.rotate);
  return vk::ComputePipeline(context, desc);
}

}  // namespace fxt
