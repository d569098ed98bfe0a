#include "effects/ao/ao_effect.h"

#include <fmt/format.h>

#include <span>

#include "effects/vulkan/command_recorder.h"
#include "effects/vulkan/gpu_buffer.h"
#include "effects/vulkan/gpu_image.h"
#include "effects/vulkan/read_grid.h"

namespace fxt {

namespace {

AoVariant checkedVariant(const AoEffectSettings& settings) {
  validate(settings);
  return variantOf(settings);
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

  vk::GpuImage depth(context_, c.width, c.height, VK_FORMAT_R32_SFLOAT);
  std::optional<vk::GpuImage> storedNormals;
  if (fromGBuffer) storedNormals.emplace(context_, c.width, c.height, VK_FORMAT_R32G32B32A32_SFLOAT);
  vk::GpuImage atlas(context_, p.atlas.width, p.atlas.height, VK_FORMAT_R32_SFLOAT);
  vk::GpuImage normals(context_, c.width, c.height, VK_FORMAT_R32G32B32A32_SFLOAT);
  vk::GpuImage gathered(context_, c.width, c.height, VK_FORMAT_R32G32_SFLOAT);
  std::optional<vk::GpuImage> blurredX, blurred;
  if (blur) {
    blurredX.emplace(context_, c.width, c.height, VK_FORMAT_R32G32_SFLOAT);
    blurred.emplace(context_, c.width, c.height, VK_FORMAT_R32G32_SFLOAT);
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

  const vk::GpuImage& output = blur ? *blurred : gathered;
  const vk::Readback finalBack = commands.download(output);
  std::optional<vk::Readback> atlasBack, normalsBack, gatheredBack, blurredXBack;
  if (options.keepIntermediates) {
    atlasBack = commands.download(atlas);
    normalsBack = commands.download(normals);
    gatheredBack = commands.download(gathered);
    if (blur) blurredXBack = commands.download(*blurredX);
  }
  commands.submitAndWait();

  const auto packed = vk::readGrid<glm::vec2>(commands, finalBack, c.width, c.height);
  result.visibility = TexelGrid<float>(c.width, c.height);
  result.mask = TexelGrid<float>(c.width, c.height);
  for (std::size_t i = 0; i < packed.texels.size(); ++i) {
    result.visibility.texels[i] = packed.texels[i].x;
    result.mask.texels[i] = packed.texels[i].y >= shader::kAoSkyDepth ? 0.0f : 1.0f;
  }
  if (options.keepIntermediates) {
    AoIntermediates mid;
    mid.atlas = vk::readGrid<float>(commands, *atlasBack, p.atlas.width, p.atlas.height);
    mid.normals = vk::readGrid<glm::vec4>(commands, *normalsBack, c.width, c.height);
    mid.gathered = vk::readGrid<glm::vec2>(commands, *gatheredBack, c.width, c.height);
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
