#include "effects/motionblur/motion_blur_effect.h"

#include <fmt/format.h>

#include "effects/vulkan/command_recorder.h"
#include "effects/vulkan/gpu_image.h"
#include "effects/vulkan/output_check.h"
#include "effects/vulkan/read_grid.h"

namespace fxt {

namespace {

MotionBlurVariant checkedVariant(const MotionBlurSettings& settings) {
  validate(settings);
  return variantOf(settings);
}

}  // namespace

MotionBlurEffect::MotionBlurEffect(const vk::VulkanContext& context,
                                   const vk::GlslCompiler& compiler, MotionBlurSettings settings)
    : context_(context),
      settings_(std::move(settings)),
      shaderRoot_(compiler.root()),
      velocity_(context, compiler, checkedVariant(settings_)),
      tileMax_(context, compiler, variantOf(settings_)),
      neighborMax_(context, compiler, variantOf(settings_)),
      reconstruction_(context, compiler, variantOf(settings_)) {}

MotionBlurRun MotionBlurEffect::run(const MotionBlurInputs& inputs,
                                    const MotionBlurRunOptions& options) const {
  FXT_CHECK_MSG(inputs.velocity.width == inputs.width() &&
                    inputs.velocity.height == inputs.height() &&
                    inputs.depth.width == inputs.width() && inputs.depth.height == inputs.height(),
                "motion blur inputs of different sizes: color {}x{}, velocity {}x{}, depth {}x{}",
                inputs.width(), inputs.height(), inputs.velocity.width, inputs.velocity.height,
                inputs.depth.width, inputs.depth.height);
  MotionBlurRun result;
  result.params = resolveMotionBlur(settings_, inputs.width(), inputs.height());
  result.health = inspect(inputs);
  const auto& c = result.params.constants;

  constexpr VkFormat kRgba = VK_FORMAT_R32G32B32A32_SFLOAT;
  constexpr VkFormat kRg = VK_FORMAT_R32G32_SFLOAT;
  vk::GpuImage color(context_, c.width, c.height, kRgba, "motion blur color");
  vk::GpuImage velocity(context_, c.width, c.height, kRg, "motion blur velocity");
  vk::GpuImage depth(context_, c.width, c.height, VK_FORMAT_R32_SFLOAT, "motion blur depth");
  vk::GpuImage packed(context_, c.width, c.height, kRgba, "motion blur packed velocity");
  vk::GpuImage tileMax(context_, c.tilesX, c.tilesY, kRg, "motion blur tile max");
  vk::GpuImage neighborMax(context_, c.tilesX, c.tilesY, kRg, "motion blur neighbor max");
  vk::GpuImage output(context_, c.width, c.height, kRgba, "motion blur output");

  vk::CommandRecorder commands(context_);
  vk::TimestampPool timestamps(context_, 4);
  timestamps.reset(commands.handle());
  commands.upload(color, inputs.color.bytes());
  commands.upload(velocity, inputs.velocity.bytes());
  commands.upload(depth, inputs.depth.bytes());
  // Filled with the unwritten-texel pattern, checked after read-back (vk::checkPassOutput).
  for (vk::GpuImage* written : {&packed, &tileMax, &neighborMax, &output}) {
    commands.prepareForCompute(*written);
  }

  timestamps.begin(commands.handle(), VelocityPass::kName);
  velocity_.record(commands, velocity, depth, packed, result.params);
  timestamps.end(commands.handle());
  commands.computeBarrier();  // TileMax and the reconstruction read the packed velocity

  timestamps.begin(commands.handle(), TileMaxPass::kName);
  tileMax_.record(commands, packed, tileMax, result.params);
  timestamps.end(commands.handle());
  commands.computeBarrier();  // NeighborMax reads the tile maxima

  timestamps.begin(commands.handle(), NeighborMaxPass::kName);
  neighborMax_.record(commands, tileMax, neighborMax, result.params);
  timestamps.end(commands.handle());
  commands.computeBarrier();  // the reconstruction reads the neighborhood maxima

  timestamps.begin(commands.handle(), ReconstructionPass::kName);
  reconstruction_.record(commands, color, packed, neighborMax, output, result.params);
  timestamps.end(commands.handle());

  FXT_CHECK_MSG(!(options.timesOnly && options.keepIntermediates), "a times-only run reads nothing back");
  if (options.timesOnly) {
    commands.submitAndWait(&timestamps);
    result.passTimes = timestamps.results();
    return result;
  }
  // Every pass's output comes back to be checked, not only the result.
  const vk::Readback outputBack = commands.download(output);
  const vk::Readback packedBack = commands.download(packed);
  const vk::Readback tileBack = commands.download(tileMax);
  const vk::Readback neighborBack = commands.download(neighborMax);
  commands.submitAndWait(&timestamps);

  // In the order the passes ran: the first pass that left a texel unwritten or non-finite is the
  // one to name (the passes after it only read what it left).
  const auto writer = [this](const char* shader, const char* pass) {
    return vk::passWriter(shaderRoot_, shader, pass);
  };
  vk::checkPassOutput(commands, packedBack, packed,
                      writer(VelocityPass::kShader, VelocityPass::kName));
  vk::checkPassOutput(commands, tileBack, tileMax,
                      writer(TileMaxPass::kShader, TileMaxPass::kName));
  vk::checkPassOutput(commands, neighborBack, neighborMax,
                      writer(NeighborMaxPass::kShader, NeighborMaxPass::kName));
  vk::checkPassOutput(commands, outputBack, output,
                      writer(ReconstructionPass::kShader, ReconstructionPass::kName));

  result.output = vk::readGrid<glm::vec4>(commands, outputBack, c.width, c.height);
  if (options.keepIntermediates) {
    result.intermediates =
        MotionBlurIntermediates{readGrid<glm::vec4>(commands, packedBack, c.width, c.height),
                                readGrid<glm::vec2>(commands, tileBack, c.tilesX, c.tilesY),
                                readGrid<glm::vec2>(commands, neighborBack, c.tilesX, c.tilesY)};
  }
  result.passTimes = timestamps.results();
  return result;
}

Image motionBlurImage(const MotionBlurEffect& effect, const MotionBlurRun& run) {
  const auto& grid = run.output;
  Image image(grid.width, grid.height);
  for (int k = 0; k < 3; ++k) {
    auto plane = image.addChannel(mbchannels::kColor[k]);
    for (std::size_t i = 0; i < grid.texels.size(); ++i) plane[i] = grid.texels[i][k];
  }
  auto& meta = image.metadata();
  meta["effect"] = "motion_blur";
  meta["setting"] = effect.settings().name;
  meta["settings"] = describe(effect.settings());
  meta["device"] = effect.device().describe();
  meta["shaders"] = effect.shaderRoot().string();
  meta["version"] = FXTRUTH_VERSION;
  vk::recordPassTimes(run.passTimes, meta);
  if (!run.health.clean()) meta["input_replaced"] = run.health.describe();
  return image;
}

}  // namespace fxt
