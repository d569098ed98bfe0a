#include "report/report_writer.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/timer.h"
#include "pipeline/baseline.h"
#include "report/embedded_assets.h"
#include "report/plane_codec.h"
#include "report/plot_specs.h"
#include "report/report_pages.h"
#include "report/row_images.h"
#include "report/run_folder.h"
#include "report/script_data.h"

namespace fxt::report {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json encodePicture(const Picture& picture) {
  json planes = json::array();
  for (const Plane& p : picture) planes.push_back(encodePlane(p.values, p.width, p.height));
  return planes;
}

// The truth a row is compared with: one data file per truth, shared by its rows.
std::string truthIdentity(const json& row) {
  return cellText(row, "scene_id") + "|" + cellText(row, "effect") + "|" + cellText(row, "radius") + "|" +
         cellText(row, "gt.key");
}

// The overview table's columns: [column, heading, unit]; intervals are added by the page
// from the "_lo"/"_hi" companions.
const std::vector<std::array<const char*, 3>> kTableColumns = {
    {"scene", "scene", ""},             {"effect", "effect", ""},
    {"tier", "tier", ""},               {"setting", "setting", ""},
    {"radius", "radius", "world"},      {"taps", "taps", ""},
    {"gt.budget", "truth budget", ""},  {"all.rmse", "RMSE", "q"},
    {"all.bias", "bias", "q"},          {"all.flip", "FLIP", "1"},
    {"all.ssim", "SSIM", "1"},          {"all.mse_noise_aware", "noise-aware MSE [95% interval]", "q^2"},
    {"all.resolved", "resolved", ""},   {"edges.rmse", "RMSE edges", "q"},
    {"moving.rmse", "RMSE moving", "q"}, {"ms", "ms", "ms"},
    {"gt.stderr_mean", "truth stderr (mean)", "q"}};

json tableRow(const json& row, std::size_t index) {
  json out = {{"i", index}, {"page", rowPageName(index)}};
  for (const auto& c : kTableColumns) {
    const auto it = row.find(c[0]);
    out[c[0]] = it == row.end() ? json(nullptr) : *it;
  }
  for (const char* extra : {"all.mse_noise_aware_lo", "all.mse_noise_aware_hi", "ms.min", "ms.max", "scene_id"}) {
    const auto it = row.find(extra);
    if (it != row.end()) out[extra] = *it;
  }
  return out;
}

json runInfo(const RunFolder& run) {
  json info = json::object();
  for (const char* key : {"spec_name", "command_line", "versions", "device", "cpu", "threads", "started_utc",
                          "finished_utc", "seconds", "rows", "truth", "output", "cache"}) {
    if (run.run.contains(key)) info[key] = run.run[key];
  }
  if (run.run.contains("scenes")) info["scenes"] = run.run["scenes"];
  return info;
}

json metricsTable(const json& row) {
  json masks = json::array();
  for (const char* mask : {"all", "edges", "moving", "static"}) {
    json m = {{"mask", mask}};
    for (const char* metric : {"pixels", "rmse", "mae", "bias", "max", "p95", "psnr", "ssim", "flip", "mse_noise_aware",
                               "mse_noise_aware_lo", "mse_noise_aware_hi", "resolved", "gt_variance"}) {
      const auto it = row.find(std::string(mask) + "." + metric);
      m[metric] = it == row.end() ? json(nullptr) : *it;
    }
    masks.push_back(m);
  }
  return masks;
}

std::uintmax_t folderBytes(const fs::path& folder) {
  std::uintmax_t total = 0;
  for (const auto& e : fs::recursive_directory_iterator(folder)) {
    if (e.is_regular_file()) total += e.file_size();
  }
  return total;
}

// Puts the finished folder `temp` in `target`'s place. Several runs may share one output folder
// (each writes an equivalent report): a rename onto an existing folder fails, so the old one is
// first renamed aside under a name of this call's own, then removed; when another writer gets
// in between, try again.
void swapIn(const fs::path& temp, const fs::path& target) {
  std::error_code error;
  for (int attempt = 0; attempt < 100; ++attempt) {
    fs::rename(temp, target, error);
    if (!error) return;
    const fs::path aside = uniqueTempPath(target);
    std::error_code moved;
    fs::rename(target, aside, moved);
    if (!moved) {
      std::error_code ignored;
      fs::remove_all(aside, ignored);
    }
  }
  throw makeError("report: cannot put {} in place of {}: {}", temp.string(), target.string(), error.message());
}

ReportSummary buildReport(const fs::path& runFolder, const ReportOptions& options);

}  // namespace

ReportSummary writeReport(const fs::path& runFolder, const ReportOptions& options) {
  try {
    return buildReport(runFolder, options);
  } catch (const fs::filesystem_error& e) {
    // A folder that cannot be made or removed is a problem with the output folder, not a bug.
    throw makeError("report: {}", e.what());
  }
}

namespace {

ReportSummary buildReport(const fs::path& runFolder, const ReportOptions& options) {
  Stopwatch watch;
  const RunFolder run = loadRunFolder(runFolder);
  PictureSources sources;
  sources.images = runFolder / "images";
  sources.cache = !options.cache.empty() ? options.cache
                  : run.run.contains("cache") && run.run["cache"].is_string()
                      ? fs::path(run.run["cache"].get<std::string>())
                      : runFolder / "cache";
  std::optional<Baseline> baseline;
  if (!options.baseline.empty()) {
    baseline = loadBaseline(options.baseline);
    sources.baselineFolder = options.baseline;
    sources.baseline = &*baseline;
  }

  const fs::path target = runFolder / "report";
  const fs::path temp = uniqueTempPath(target);
  // A failure part way leaves the previous report, and no half-written folder.
  struct RemoveOnFailure {
    fs::path path;
    bool done = false;
    ~RemoveOnFailure() {
      std::error_code ignored;
      if (!done) fs::remove_all(path, ignored);
    }
  } guard{temp};
  fs::create_directories(temp / "assets");
  fs::create_directories(temp / "data");
  for (const EmbeddedAsset& asset : embeddedAssets()) writeReportFile(temp / asset.path, asset.bytes);

  // Truths: one per scene, effect, radius and key; rows point at theirs by index.
  const std::size_t rowCount = run.rows.size();
  std::vector<std::size_t> truthOfRow(rowCount);
  std::vector<std::size_t> firstRowOfTruth;
  std::map<std::string, std::size_t> truthIndex;
  for (std::size_t i = 0; i < rowCount; ++i) {
    const auto [it, fresh] = truthIndex.emplace(truthIdentity(run.rows[i]), firstRowOfTruth.size());
    if (fresh) firstRowOfTruth.push_back(i);
    truthOfRow[i] = it->second;
  }
  // A picture that cannot be found costs its rows their viewer, not the report: the page says
  // what is missing (a gate's report must not fail the gate).
  std::vector<std::optional<TruthPictures>> truths(firstRowOfTruth.size());
  std::vector<std::string> truthProblems(firstRowOfTruth.size());
  tbb::parallel_for(std::size_t{0}, truths.size(), [&](std::size_t t) {
    const json& row = run.rows[firstRowOfTruth[t]];
    json data = {{"kind", "truth"}, {"id", t}, {"label", truthLabel(row)}, {"key", cellText(row, "gt.key")}};
    try {
      truths[t] = loadTruthPictures(row, sources);
      json layers = {{"truth", encodePicture(truths[t]->truth)}};
      if (truths[t]->stderr_) layers["stderr"] = encodePlane(truths[t]->stderr_->values, truths[t]->stderr_->width,
                                                             truths[t]->stderr_->height);
      if (truths[t]->heightField) layers["heightfield"] = encodePicture(*truths[t]->heightField);
      data["source"] = truths[t]->source;
      data["layers"] = layers;
    } catch (const Error& e) {
      truthProblems[t] = e.what();
      data["missing"] = truthProblems[t];
    }
    writeReportFile(temp / truthDataName(t), dataScript(data));
  });

  std::map<std::string, json> verdictRows;
  if (run.verdict && run.verdict->contains("rows")) {
    for (const auto& v : (*run.verdict)["rows"]) {
      if (v.contains("row_key") && v["row_key"].is_string()) verdictRows[v["row_key"].get<std::string>()] = v;
    }
  }

  std::atomic<std::size_t> rowsWithoutPictures{0};
  tbb::parallel_for(std::size_t{0}, rowCount, [&](std::size_t i) {
    const json& row = run.rows[i];
    json layers = json::object();
    std::vector<std::string> notes;
    std::string missing = truthProblems[truthOfRow[i]];
    if (missing.empty()) {
      try {
        const RowPictures pictures = loadRowPictures(row, *truths[truthOfRow[i]], sources);
        layers["shader"] = encodePicture(pictures.candidate);
        const auto plane = [](const Plane& p) { return encodePlane(p.values, p.width, p.height); };
        if (pictures.signedError) layers["error"] = plane(*pictures.signedError);
        if (pictures.flip) layers["flip"] = plane(*pictures.flip);
        if (pictures.baseline) layers["baseline"] = encodePicture(*pictures.baseline);
        if (pictures.baselineDiff) layers["baseline_diff"] = plane(*pictures.baselineDiff);
        notes = pictures.notes;
      } catch (const Error& e) {
        missing = e.what();
      }
    }
    json data = {{"kind", "row"},
                 {"index", i},
                 {"rows", rowCount},
                 {"prev", i > 0 ? json(rowPageName(i - 1)) : json(nullptr)},
                 {"next", i + 1 < rowCount ? json(rowPageName(i + 1)) : json(nullptr)},
                 {"truth", truthOfRow[i]},
                 {"identity", rowIdentity(row)},
                 {"row", row},
                 {"metrics", metricsTable(row)},
                 {"notes", notes},
                 {"layers", layers}};
    if (!missing.empty()) {
      data["missing"] = missing;
      ++rowsWithoutPictures;
      spdlog::warn("report: no pictures for {}: {}", rowIdentity(row), missing);
    }
    const auto v = verdictRows.find(cellText(row, "row_key"));
    if (v != verdictRows.end()) data["gate"] = v->second;
    writeReportFile(temp / rowDataName(i), dataScript(data));
    writeReportFile(temp / rowPageName(i), rowPageHtml(i, truthOfRow[i]));
  });

  // The truths' stderr on one axis: up to the largest 99.9th percentile over the truths.
  std::vector<StderrHistogram> histograms;
  double top = 0.0;
  std::vector<std::vector<float>> finite(truths.size());
  for (std::size_t t = 0; t < truths.size(); ++t) {
    if (!truths[t] || !truths[t]->stderr_) continue;
    for (const float v : truths[t]->stderr_->values) {
      if (std::isfinite(v)) finite[t].push_back(v);
    }
    if (finite[t].empty()) continue;
    auto q = finite[t];
    const auto k = static_cast<std::ptrdiff_t>(std::floor(0.999 * static_cast<double>(q.size() - 1)));
    std::nth_element(q.begin(), q.begin() + k, q.end());
    top = std::max(top, static_cast<double>(q[static_cast<std::size_t>(k)]));
  }
  if (top > 0.0) {
    for (std::size_t t = 0; t < truths.size(); ++t) {
      if (!finite[t].empty()) histograms.push_back(stderrHistogram(truthLabel(run.rows[firstRowOfTruth[t]]), finite[t], top, 40));
    }
  }

  json table = json::array();
  for (std::size_t i = 0; i < rowCount; ++i) {
    json r = tableRow(run.rows[i], i);
    const auto v = verdictRows.find(cellText(run.rows[i], "row_key"));
    if (v != verdictRows.end()) r["gate"] = v->second.value("status", "");
    table.push_back(std::move(r));
  }
  json columns = json::array();
  for (const auto& c : kTableColumns) columns.push_back({{"column", c[0]}, {"label", c[1]}, {"unit", c[2]}});
  if (run.verdict) columns.push_back({{"column", "gate"}, {"label", "gate"}, {"unit", ""}});
  json plots = json::array();
  for (const PlotSpec& p : plotSpecs(run.rows, histograms)) plots.push_back({{"id", p.id}, {"title", p.title}, {"spec", p.spec}});
  json overview = {{"kind", "overview"}, {"run", runInfo(run)}, {"columns", columns}, {"rows", table}, {"plots", plots}};
  if (run.verdict) {
    json v = *run.verdict;
    v.erase("rows");
    overview["verdict"] = v;
  }
  writeReportFile(temp / kOverviewData, dataScript(overview));
  writeReportFile(temp / kOverviewPage, overviewPageHtml());

  // Measured before the swap: once in place, another writer may replace it.
  const std::uintmax_t bytes = folderBytes(temp);
  swapIn(temp, target);
  guard.done = true;
  ReportSummary summary{target, rowCount, truths.size(), bytes, 0.0, rowsWithoutPictures.load()};
  summary.seconds = watch.seconds();
  return summary;
}

}  // namespace

}  // namespace fxt::report
