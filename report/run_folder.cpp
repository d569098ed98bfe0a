#include "report/run_folder.h"

#include <fmt/format.h>

#include <fstream>

#include "core/error.h"
#include "core/file_name.h"

namespace fxt::report {

namespace fs = std::filesystem;

namespace {

nlohmann::json readJson(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw makeError("report: {} is missing (is this the output folder of fxtruth run, sweep or gate?)",
                           path.string());
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw makeError("report: {} is not valid JSON: {}", path.string(), e.what());
  }
}

}  // namespace

RunFolder loadRunFolder(const fs::path& folder) {
  RunFolder out;
  out.folder = folder;
  const fs::path results = folder / "results.json";
  nlohmann::json all = readJson(results);
  if (!all.is_object() || !all.contains("rows") || !all["rows"].is_array() || !all.contains("run")) {
    throw makeError("report: {} has no \"run\" and \"rows\": not a run's results", results.string());
  }
  out.run = std::move(all["run"]);
  out.rows = std::move(all["rows"]);
  for (const auto& row : out.rows) {
    for (const char* column : {"scene_id", "effect", "setting", "row_key"}) {
      if (!row.contains(column) || !row[column].is_string()) {
        throw makeError("report: a row of {} has no text column '{}'", results.string(), column);
      }
    }
  }
  if (fs::exists(folder / "verdict.json")) out.verdict = readJson(folder / "verdict.json");
  return out;
}

std::string cellText(const nlohmann::json& row, const std::string& column) {
  const auto it = row.find(column);
  if (it == row.end() || it->is_null()) return "";
  if (it->is_string()) return it->get<std::string>();
  if (it->is_boolean()) return it->get<bool>() ? "true" : "false";
  if (it->is_number_integer()) return fmt::format("{}", it->get<std::int64_t>());
  if (it->is_number()) return fmt::format("{}", it->get<double>());
  return it->dump();
}

RowImageNames rowImageNames(const nlohmann::json& row) {
  const std::string scene = row.at("scene_id").get<std::string>();
  const std::string effect = row.at("effect").get<std::string>();
  const std::string key = row.at("row_key").get<std::string>();
  const std::string truthKey = cellText(row, "gt.key");
  RowImageNames names;
  names.gbuffer = scene + ".gbuffer.exr";
  if (effect == "ao") {
    const double radius = row.at("radius").get<double>();
    const std::string stem = fmt::format("{}.ao.r{}.{}.{}", scene, radius, safeFileStem(row.at("setting").get<std::string>()),
                                         key.substr(0, 8));
    names.candidate = stem + ".exr";
    names.errorMaps = stem + ".error.exr";
    const std::string truth = fmt::format("{}.truth.ao.r{}.{}", scene, radius, truthKey.substr(0, 8));
    names.truth = truth + ".exr";
    names.heightField = truth + ".heightfield.exr";
  } else {
    const std::string stem = fmt::format("{}.{}.{}.{}", scene, effect, safeFileStem(row.at("setting").get<std::string>()),
                                         key.substr(0, 8));
    names.candidate = stem + ".exr";
    names.errorMaps = stem + ".error.exr";
    names.truth = fmt::format("{}.truth.mb.{}.exr", scene, safeFileStem(truthKey).substr(0, 14));
  }
  return names;
}

std::string truthLabel(const nlohmann::json& row) {
  std::string label = cellText(row, "scene_id") + " " + cellText(row, "effect");
  if (cellText(row, "effect") == "ao") label += " r=" + cellText(row, "radius");
  return label + " budget " + cellText(row, "gt.budget");
}

std::string rowIdentity(const nlohmann::json& row) {
  std::string id = cellText(row, "scene_id") + "/" + cellText(row, "effect") + "/" + cellText(row, "setting");
  if (cellText(row, "effect") == "ao") id += "/r=" + cellText(row, "radius");
  return id + "/budget " + cellText(row, "gt.budget");
}

}  // namespace fxt::report
