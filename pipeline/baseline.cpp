#include "pipeline/baseline.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "core/content_hash.h"
#include "core/error.h"
#include "core/file_name.h"
#include "core/image_io.h"
#include "pipeline/row_store.h"

namespace fxt {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Size, channel names (sorted: EXR keeps its own order) and pixel bits: what the gate compares.
std::string pixelChecksum(const Image& image) {
  ContentHash h;
  h.value(image.width()).value(image.height());
  std::vector<std::string> names = image.channelNames();
  std::sort(names.begin(), names.end());
  for (const auto& name : names) {
    const auto plane = image.channel(name);
    h.text(name).bytes(plane.data(), plane.size_bytes());
  }
  return h.hex();
}

}  // namespace

std::string rowIdentity(const ResultRow& row) {
  std::string id = row.text("scene_id") + "/" + row.text("effect") + "/" + row.text("setting");
  if (row.text("effect") == "ao") id += "/r=" + row.text("radius");
  return id + "/budget " + row.text("gt.budget");
}

bool filterMatchesRow(const PlanFilter& filter, const ResultRow& row) {
  return filter.matches(row.text("scene_id"), row.text("scene"), row.text("effect"), row.text("setting"));
}

Baseline loadBaseline(const fs::path& folder) {
  const fs::path file = folder / "baseline.json";
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    throw makeError("{}: no baseline here (make one with `fxtruth baseline create SPEC --baseline {}`)",
                    file.string(), folder.string());
  }
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  json doc;
  try {
    doc = json::parse(text.str());
  } catch (const json::exception& e) {
    throw makeError("{}: malformed JSON: {}", file.string(), e.what());
  }
  if (!doc.is_object() || doc.value("format", "") != kBaselineFormat) {
    throw makeError("{}: not a {} file", file.string(), kBaselineFormat);
  }
  Baseline b;
  b.meta = doc.value("meta", json::object());
  const json entries = doc.value("entries", json::array());
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const std::string where = fmt::format("{}: entries[{}]", file.string(), i);
    const json& e = entries[i];
    if (!e.is_object() || !e.contains("row") || !e.contains("image") || !e.contains("image_checksum")) {
      throw makeError("{}: expected row, image and image_checksum", where);
    }
    BaselineEntry entry;
    try {
      entry.row = rowFromJson(e["row"]);
    } catch (const std::exception& ex) {
      throw makeError("{}: row: {}", where, ex.what());
    }
    entry.image = e["image"].get<std::string>();
    entry.imageChecksum = e["image_checksum"].get<std::string>();
    // Image names come from the file: names are never paths outside the folder.
    if (entry.image.find("..") != std::string::npos || fs::path(entry.image).is_absolute()) {
      throw makeError("{}: image '{}' is not inside the baseline folder", where, entry.image);
    }
    const std::string id = rowIdentity(entry.row);
    if (!b.entries.emplace(id, std::move(entry)).second) throw makeError("{}: row '{}' twice", where, id);
  }
  return b;
}

Image loadBaselineImage(const fs::path& folder, const BaselineEntry& entry) {
  const fs::path path = folder / entry.image;
  Image image = readExr(path);
  if (pixelChecksum(image) != entry.imageChecksum) {
    throw makeError("{}: the image does not match the checksum baseline.json records (edited or damaged); "
                    "recreate the baseline",
                    path.string());
  }
  return image;
}

BaselineWriter::BaselineWriter(fs::path folder) : folder_(std::move(folder)) {
  fs::create_directories(folder_ / "images");
}

void BaselineWriter::add(const ResultRow& row, const Image& image) {
  const std::string id = rowIdentity(row);
  BaselineEntry entry;
  entry.row = row;
  entry.imageChecksum = pixelChecksum(image);
  entry.image = "images/" + safeFileStem(id) + "." + ContentHash().text(id).hex().substr(0, 8) + ".exr";
  writeExr(image, folder_ / entry.image);
  entries_[id] = std::move(entry);
}

void BaselineWriter::keep(const Baseline& previous, const fs::path& previousFolder) {
  for (const auto& [id, entry] : previous.entries) {
    if (entries_.count(id)) continue;
    if (fs::weakly_canonical(previousFolder) != fs::weakly_canonical(folder_)) {
      const Image image = loadBaselineImage(previousFolder, entry);
      add(entry.row, image);
    } else {
      entries_[id] = entry;
    }
  }
}

void BaselineWriter::commit(const json& meta) {
  json entries = json::array();
  for (const auto& [id, e] : entries_) {
    entries.push_back({{"id", id}, {"row", rowToJson(e.row)}, {"image", e.image}, {"image_checksum", e.imageChecksum}});
  }
  const json doc = {{"format", kBaselineFormat}, {"meta", meta}, {"entries", entries}};
  writeTextAtomically(folder_ / "baseline.json", doc.dump(1) + "\n");
}

}  // namespace fxt
