#include "report/row_images.h"

#include <cmath>

#include "core/error.h"
#include "core/image_io.h"
#include "effects/ao/ao_inputs.h"
#include "effects/motionblur/motion_blur_inputs.h"
#include "groundtruth/ao_integrator.h"
#include "groundtruth/gbuffer.h"
#include "groundtruth/gt_cache.h"
#include "groundtruth/mb_integrator.h"
#include "metrics/comparison.h"
#include "report/run_folder.h"

namespace fxt::report {

namespace fs = std::filesystem;

namespace {

Plane planeOf(const Image& image, const std::string& channel) {
  const auto values = image.channel(channel);
  return {image.width(), image.height(), std::vector<float>(values.begin(), values.end())};
}

Picture pictureOf(const Image& image, const std::vector<std::string>& channels) {
  Picture out;
  for (const auto& c : channels) out.push_back(planeOf(image, c));
  return out;
}

std::vector<std::string> names(const char* const (&list)[3]) { return {list[0], list[1], list[2]}; }

std::optional<Image> readIfThere(const fs::path& path) {
  if (!fs::exists(path)) return std::nullopt;
  return readExr(path);
}

// Mean over channels of a - b; NaN where either is not finite.
Plane meanDifference(const Picture& a, const Picture& b) {
  FXT_CHECK(a.size() == b.size() && !a.empty());
  Plane out{a[0].width, a[0].height, std::vector<float>(a[0].values.size(), 0.0f)};
  for (std::size_t c = 0; c < a.size(); ++c) {
    FXT_CHECK(a[c].values.size() == out.values.size() && b[c].values.size() == out.values.size());
    for (std::size_t i = 0; i < out.values.size(); ++i) out.values[i] += a[c].values[i] - b[c].values[i];
  }
  const auto n = static_cast<float>(a.size());
  for (float& v : out.values) v = std::isfinite(v) ? v / n : std::nanf("");
  return out;
}

}  // namespace

TruthPictures loadTruthPictures(const nlohmann::json& row, const PictureSources& sources) {
  const RowImageNames files = rowImageNames(row);
  const bool ao = cellText(row, "effect") == "ao";
  TruthPictures out;
  const GroundTruthCache cache(sources.cache);
  std::optional<Image> truth = readIfThere(sources.images / files.truth);
  out.source = "images/" + files.truth;
  const std::string key = cellText(row, "gt.key");
  if (!truth && !key.empty() && cellText(row, "gt.kind") != "sharp-frame") {
    truth = cache.load(key);
    out.source = "cache (" + key + ")";
  }
  if (ao) {
    if (!truth) throw makeError("report: the AO truth of row {} is neither {} nor in the cache {}", rowIdentity(row),
                                (sources.images / files.truth).string(), sources.cache.string());
    out.truth = pictureOf(*truth, {aochannel::kVisibility});
    out.stderr_ = planeOf(*truth, aochannel::kStderr);
    std::optional<Image> hf = readIfThere(sources.images / files.heightField);
    const std::string hfKey = cellText(row, "gt.heightfield_key");
    if (!hf && !hfKey.empty() && hfKey != "none") hf = cache.load(hfKey);
    if (hf) out.heightField = pictureOf(*hf, {aochannel::kVisibility});
    return out;
  }
  if (truth) {
    out.truth = pictureOf(*truth, names(mbchannel::kColor));
    out.stderr_ = planeOf(*truth, mbchannel::kStderr);
    return out;
  }
  // A scene nothing moves in: the truth is the sharp frame, exact (no stderr).
  const std::optional<Image> gbuffer = readIfThere(sources.images / files.gbuffer);
  if (!gbuffer) {
    throw makeError("report: the motion-blur truth of row {} is neither {} nor in the cache {}, and there is no {}",
                    rowIdentity(row), (sources.images / files.truth).string(), sources.cache.string(),
                    (sources.images / files.gbuffer).string());
  }
  out.truth = pictureOf(*gbuffer, names(gbuffer::kColor));
  out.source = "images/" + files.gbuffer + " (the sharp frame)";
  return out;
}

RowPictures loadRowPictures(const nlohmann::json& row, const TruthPictures& truth, const PictureSources& sources) {
  const RowImageNames files = rowImageNames(row);
  const bool ao = cellText(row, "effect") == "ao";
  const std::vector<std::string> channels = ao ? std::vector<std::string>{aochannels::kVisibility}
                                               : names(mbchannels::kColor);
  RowPictures out;
  std::optional<Image> candidate = readIfThere(sources.images / files.candidate);
  if (!candidate) candidate = GroundTruthCache(sources.cache / "outputs").load(cellText(row, "row_key"));
  if (!candidate) {
    throw makeError("report: the shader output of row {} is neither {} nor in the store {}", rowIdentity(row),
                    (sources.images / files.candidate).string(), (sources.cache / "outputs").string());
  }
  out.candidate = pictureOf(*candidate, channels);
  if (const auto errors = readIfThere(sources.images / files.errorMaps)) {
    out.signedError = planeOf(*errors, metrics::errormap::kSigned);
    if (errors->hasChannel(metrics::errormap::kFlip)) out.flip = planeOf(*errors, metrics::errormap::kFlip);
  } else {
    // Without the run's error maps: the same signed error from the two pictures; no FLIP map.
    Plane e = meanDifference(out.candidate, truth.truth);
    out.signedError = std::move(e);
    out.notes.push_back("no " + files.errorMaps + ": signed error computed from the two images, no FLIP map");
  }
  if (sources.baseline) {
    const auto it = sources.baseline->entries.find(rowIdentity(row));
    if (it == sources.baseline->entries.end()) {
      out.notes.push_back("no baseline row for this setting (a new row)");
    } else {
      const Image image = loadBaselineImage(sources.baselineFolder, it->second);
      out.baseline = pictureOf(image, channels);
      out.baselineDiff = meanDifference(out.candidate, *out.baseline);
    }
  }
  return out;
}

}  // namespace fxt::report
