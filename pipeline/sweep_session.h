// What every sweep step shares once per process: the Vulkan device, the shader compiler, the
// ground-truth cache, the row store, the versions every key and row names, and Embree.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "effects/vulkan/glsl_compiler.h"
#include "effects/vulkan/vulkan_context.h"
#include "groundtruth/embree_device.h"
#include "groundtruth/gt_cache.h"
#include "pipeline/plan_filter.h"
#include "pipeline/row_store.h"
#include "pipeline/shard_plan.h"
#include "pipeline/versions.h"
#include "scenes/asset_path.h"

namespace fxt {

struct RunOptions {
  std::filesystem::path output = "out";       // tables, images, summary.md, run.json
  std::filesystem::path cache = "out/cache";  // ground truth and finished rows
  std::string device;                         // Vulkan device ("" = lavapipe)
  std::filesystem::path shaders;              // shader folder ("" = the built-in one)
  bool images = true;                         // shader outputs and error maps as EXR
  std::vector<std::string> commandLine;       // recorded in run.json
  PlanFilter filter;                          // which rows of the plan run
  SceneLoadOptions scenes;                    // --allow-outside-assets
  std::optional<ShardSelection> shard;        // --shard I/N: only that part of the rows (shard_plan.h)
  bool assemble = false;                      // --assemble: every row from the store, none computed
};

struct SweepSession {
  explicit SweepSession(const RunOptions& options);

  const RunOptions& options;
  GroundTruthCache cache;
  RowStore rows;
  GroundTruthCache outputs;  // each row's shader output, by the row's key (the gate reads them)
  std::unique_ptr<vk::VulkanContext> vulkan;
  std::unique_ptr<vk::GlslCompiler> compiler;
  Versions versions;
  EmbreeDevice embree;
};

}  // namespace fxt
