#include "effects/ao/ao_effect.h"

#include <fmt/format.h>

#include <span>

#include "effects/vulkan/command_recorder.h"
#include "effects/vulkan/gpu_buffer.h"
#include "effects/vulkan/gpu_image.h"
#include "effects/vulkan/output_check.h"
#include "effects/vulkan/read_grid.h"

namespace fxt {

namespace {

AoVariant checkedVariant(const AoEffectSettings& settings) {
  validate(settings);
  return variantOf(settings);
}

// The atlas texels no level covers still hold the unwritten-texel fill; the intermediates give
// them as 0, as the twin's atlas has them.
TexelGrid<float> atlasWithoutFill(TexelGrid<float> atlas, const DepthMipAtlas& layout) {
  std::vector<bool> covered(atlas.texels.size(), false);
  for (const MipRect& r : layout.levels) {
    for (int y = r.y; y < r.y + r.height; ++y) {
      for (int x = r.x; x < r.x + r.width; ++x) {
        covered[static_cast<std::size_t>(y) * static_cast<std::size_t>(atlas.width) +
                static_cast<std::size_t>(x)] = true;
      }
    }
  }
  for (std::size_t i = 0; i < atlas.texels.size(); ++i) {
    if (!covered[i]) atlas.texels[i] = 0.0f;
  }
  return atlas;
}

}  // namespace

AoEffect::AoEffect(const vk::VulkanContext& context, const vk::GlslCompiler& compiler,
                   AoEffectSettings settings)
    : context_(context),
      settings_(std::move(settings)),
      shaderRoot_(compiler.root()),
      cameraSpaceZ_(context, compiler, checkedVariant(settings_)),
      normals_(context, compiler, variantOf(settings_)),
      depthMips_(context, compiler, variantOf(settings_)),
      gather_(context, compiler, variantOf(settings_)),
      blur_(context, compiler, variantOf(settings_)) {}

AoEffectRun AoEffect::run(const AoEffectInputs& inputs, const AoRunOptions& options) const {
  AoEffectRun result;
  result.params = resolveAoEffect(settings_, inputs.camera, inputs.width(), inputs.height());
  AoStoredInputs stored = storeAoInputs(inputs, settings_);
  result.health = stored.health;
  const AoEffectParams& p = result.params;
  const auto& c = p.constants;
  const bool fromGBuffer = p.variant.normalSource == NormalSource::GBuffer;
  const bool mips = c.mipLevels > 1;
  const bool blur = p.variant.blurRadius > 0;

  vk::GpuImage depth(context_, c.width, c.height, VK_FORMAT_R32_SFLOAT, "ao depth");
  std::optional<vk::GpuImage> storedNormals;
  if (fromGBuffer) {
    storedNormals.emplace(context_, c.width, c.height, VK_FORMAT_R32G32B32A32_SFLOAT,
                          "ao G-buffer normals");
  }
  vk::GpuImage atlas(context_, p.atlas.width, p.atlas.height, VK_FORMAT_R32_SFLOAT,
                     "ao depth mip atlas");
  vk::GpuImage normals(context_, c.width, c.height, VK_FORMAT_R32G32B32A32_SFLOAT, "ao normals");
  vk::GpuImage gathered(context_, c.width, c.height, VK_FORMAT_R32G32_SFLOAT, "ao gathered");
  std::optional<vk::GpuImage> blurredX, blurred;
  if (blur) {
    blurredX.emplace(context_, c.width, c.height, VK_FORMAT_R32G32_SFLOAT, "ao blurred x");
    blurred.emplace(context_, c.width, c.height, VK_FORMAT_R32G32_SFLOAT, "ao blurred");
  }
  vk::GpuBuffer tables(context_, sizeof(shader::AoTables),
                       VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                       vk::BufferMemory::DeviceLocal);

  vk::CommandRecorder commands(context_);
  vk::TimestampPool timestamps(context_, 6);
  const VkCommandBuffer cb = commands.handle();
  timestamps.reset(cb);
  commands.upload(depth, stored.depth.bytes());
  if (storedNormals) commands.upload(*storedNormals, stored.normals.bytes());
  commands.upload(tables, std::as_bytes(std::span(&p.tables, 1)));
  // Filled with the unwritten-texel pattern, checked after read-back (vk::checkPassOutput).
  for (vk::GpuImage* written : {&atlas, &normals, &gathered}) commands.prepareForCompute(*written);
  if (blur) {
    commands.prepareForCompute(*blurredX);
    commands.prepareForCompute(*blurred);
  }

  timestamps.begin(cb, CameraSpaceZPass::kName);
  cameraSpaceZ_.record(commands, depth, atlas, p);
  timestamps.end(cb);
  commands.computeBarrier();  // the normals (from depth), the mips and the gather read level 0

  timestamps.begin(cb, NormalPass::kName);
  normals_.record(commands, fromGBuffer ? *storedNormals : atlas, normals, p);
  timestamps.end(cb);

  if (mips) {
    // No barrier against the normal pass: both only read level 0, and the mips write other texels.
    timestamps.begin(cb, DepthMipPass::kName);
    depthMips_.record(commands, atlas, tables, p);
    timestamps.end(cb);
  }
  commands.computeBarrier();  // the gather reads the normals and every level of the pyramid

  timestamps.begin(cb, AoGatherPass::kName);
  gather_.record(commands, atlas, normals, tables, gathered, p);
  timestamps.end(cb);

  if (blur) {
    commands.computeBarrier();  // the horizontal blur reads the gathered (V, z)
    timestamps.begin(cb, BilateralBlurPass::kHorizontalName);
    blur_.record(commands, BlurAxis::Horizontal, gathered, tables, *blurredX, p);
    timestamps.end(cb);
    commands.computeBarrier();  // the vertical blur reads the horizontal one's output
    timestamps.begin(cb, BilateralBlurPass::kVerticalName);
    blur_.record(commands, BlurAxis::Vertical, *blurredX, tables, *blurred, p);
    timestamps.end(cb);
  }

  FXT_CHECK_MSG(!(options.timesOnly && options.keepIntermediates), "a times-only run reads nothing back");
  if (options.timesOnly) {
    commands.submitAndWait(&timestamps);
    result.passTimes = timestamps.results();
    return result;
  }
  // Every pass's output comes back to be checked, not only the result.
  const vk::Readback atlasBack = commands.download(atlas);
  const vk::Readback normalsBack = commands.download(normals);
  const vk::Readback gatheredBack = commands.download(gathered);
  std::optional<vk::Readback> blurredXBack, blurredBack;
  if (blur) {
    blurredXBack = commands.download(*blurredX);
    blurredBack = commands.download(*blurred);
  }
  commands.submitAndWait(&timestamps);

  // In the order the passes ran: the first pass that left a texel unwritten or non-finite is the
  // one to name (the passes after it only read what it left). Each writes its own texels of the
  // atlas; those no level covers are never written, nor read.
  const auto writer = [this](const char* shader, const char* pass) {
    return vk::passWriter(shaderRoot_, shader, pass);
  };
  const auto rect = [](const MipRect& r) { return vk::TexelRect{r.x, r.y, r.width, r.height}; };
  vk::checkPassOutput(commands, atlasBack, atlas,
                      writer(CameraSpaceZPass::kShader, CameraSpaceZPass::kName),
                      rect(p.atlas.levels[0]));
  vk::checkPassOutput(commands, normalsBack, normals,
                      writer(fromGBuffer ? NormalPass::kDecodeShader : NormalPass::kFromDepthShader,
                             NormalPass::kName));
  const std::string mipWriter = writer(DepthMipPass::kShader, DepthMipPass::kName);
  for (std::size_t m = 1; m < p.atlas.levels.size(); ++m) {
    vk::checkPassOutput(commands, atlasBack, atlas, mipWriter, rect(p.atlas.levels[m]));
  }
  vk::checkPassOutput(commands, gatheredBack, gathered,
                      writer(AoGatherPass::kShader, AoGatherPass::kName));
  if (blur) {
    vk::checkPassOutput(commands, *blurredXBack, *blurredX,
                        writer(BilateralBlurPass::kShader, BilateralBlurPass::kHorizontalName));
    vk::checkPassOutput(commands, *blurredBack, *blurred,
                        writer(BilateralBlurPass::kShader, BilateralBlurPass::kVerticalName));
  }

  const auto packed =
      vk::readGrid<glm::vec2>(commands, blur ? *blurredBack : gatheredBack, c.width, c.height);
  result.visibility = TexelGrid<float>(c.width, c.height);
  result.mask = TexelGrid<float>(c.width, c.height);
  for (std::size_t i = 0; i < packed.texels.size(); ++i) {
    result.visibility.texels[i] = packed.texels[i].x;
    result.mask.texels[i] = packed.texels[i].y >= shader::kAoSkyDepth ? 0.0f : 1.0f;
  }
  if (options.keepIntermediates) {
    AoIntermediates mid;
    mid.atlas = atlasWithoutFill(
        vk::readGrid<float>(commands, atlasBack, p.atlas.width, p.atlas.height), p.atlas);
    mid.normals = vk::readGrid<glm::vec4>(commands, normalsBack, c.width, c.height);
    mid.gathered = vk::readGrid<glm::vec2>(commands, gatheredBack, c.width, c.height);
    if (blur) {
      mid.blurredX = vk::readGrid<glm::vec2>(commands, *blurredXBack, c.width, c.height);
      mid.blurred = packed;
    }
    mid.stored = std::move(stored);
    result.intermediates = std::move(mid);
  }
  result.passTimes = timestamps.results();
  return result;
}

Image aoEffectImage(const AoEffect& effect, const AoEffectRun& run) {
  Image image(run.visibility.width, run.visibility.height);
  auto v = image.addChannel(aochannels::kVisibility);
  auto mask = image.addChannel(aochannels::kMask);
  for (std::size_t i = 0; i < run.visibility.texels.size(); ++i) {
    v[i] = run.visibility.texels[i];
    mask[i] = run.mask.texels[i];
  }
  auto& meta = image.metadata();
  meta["effect"] = "ao";
  meta["setting"] = effect.settings().name;
  meta["settings"] = describe(effect.settings());
  meta["ao.radius"] = fmt::format("{:g}", effect.settings().radius);
  meta["ao.spiral_turns"] = fmt::format("{:g}", run.params.kernel.spiralTurns);
  meta["ao.mip_levels"] = fmt::format("{}", run.params.constants.mipLevels);
  meta["ao.sky"] = "ao.V = 1 and ao.mask = 0 on sky";
  meta["device"] = effect.device().describe();
  meta["shaders"] = effect.shaderRoot().string();
  meta["version"] = FXTRUTH_VERSION;
  vk::recordPassTimes(run.passTimes, meta);
  if (!run.health.clean()) meta["input_replaced"] = run.health.describe();
  return image;
}

}  // namespace fxt
