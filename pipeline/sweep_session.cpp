#include "pipeline/sweep_session.h"

namespace fxt {

SweepSession::SweepSession(const RunOptions& o) : options(o), cache(o.cache), rows(o.cache / "rows"), outputs(o.cache / "outputs") {
  vk::VulkanOptions vo;
  vo.device = o.device;
  vulkan = std::make_unique<vk::VulkanContext>(vo);
  compiler = std::make_unique<vk::GlslCompiler>(o.shaders.empty() ? vk::builtinShaderDir() : o.shaders);
  versions = collectVersions(vulkan->info().describe(), compiler->root());
}

}  // namespace fxt
