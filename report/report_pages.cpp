#include "report/report_pages.h"

#include <fmt/format.h>

namespace fxt::report {

namespace {

// Only the report's own files may run or style the page: no inline script or handler runs
// even if markup were ever injected.
constexpr const char* kHead = R"(<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:; connect-src 'none'">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title}</title>
<link rel="stylesheet" href="assets/report.css">
</head>
)";

}  // namespace

std::string rowPageName(std::size_t row) { return fmt::format("row-{:04}.html", row); }
std::string rowDataName(std::size_t row) { return fmt::format("data/row-{:04}.js", row); }
std::string truthDataName(std::size_t truth) { return fmt::format("data/truth-{:03}.js", truth); }

std::string overviewPageHtml() {
  return fmt::format(kHead, fmt::arg("title", "fxtruth report")) + R"(<body data-page="overview">
<header><h1 id="title">fxtruth report</h1><p id="subtitle"></p></header>
<main>
<section id="verdict" hidden></section>
<section id="run"><h2>Run</h2><table id="run-table" class="kv"></table><div id="notes"></div></section>
<section id="rows"><h2>Rows</h2>
<div class="controls"><label>filter <input id="filter" type="search" placeholder="scene, effect, setting..."></label>
<label>effect <select id="effect-filter"><option value="">all</option><option value="ao">ao</option><option value="motion_blur">motion_blur</option></select></label>
<span id="row-count"></span></div>
<p class="hint">Click a header to sort, a row to open its images. Noise-aware MSE: the truth's own variance removed, with its confidence interval; "resolved": the interval excludes 0.</p>
<div class="table-wrap"><table id="row-table" class="rows"><thead></thead><tbody></tbody></table></div>
</section>
<section id="plots"><h2>Plots</h2><p class="hint">Hover a point for its setting; click it to open the row.</p><div id="plot-list"></div></section>
</main>
<div id="tooltip" hidden></div>
<script src="assets/vega.js"></script>
<script src="assets/common.js"></script>
<script src="assets/overview.js"></script>
<script src="data/overview.js"></script>
</body>
</html>
)";
}

std::string rowPageHtml(std::size_t row, std::size_t truth) {
  return fmt::format(kHead, fmt::arg("title", "fxtruth row")) + fmt::format(R"(<body data-page="row" data-row="{row}">
<header><p><a href="index.html">&larr; overview</a> <a id="prev" href="#">&lsaquo; previous</a> <a id="next" href="#">next &rsaquo;</a></p>
<h1 id="title"></h1><p id="subtitle"></p></header>
<main>
<section id="viewer-section"><h2>Images</h2>
<div class="controls" id="viewer-controls">
<label>A <select id="layer-a"></select></label>
<label>B <select id="layer-b"></select></label>
<label><input type="radio" name="mode" value="wipe" id="mode-wipe" checked> wipe</label>
<label><input type="radio" name="mode" value="flip" id="mode-flip"> flip</label>
<label id="exposure-label">exposure <input id="exposure" type="range" min="-6" max="6" step="0.25" value="0"> <span id="exposure-value">0 EV</span></label>
<label>zoom <span id="zoom-value">1x</span></label>
<button id="zoom-reset" type="button">fit</button>
</div>
<p class="hint">Keys: space flips A/B, 1 shows A, 2 shows B, w wipe, +/- zoom, 0 fit. Drag to pan, wheel to zoom (nearest-neighbour, up to 64x); every view below follows.</p>
<div class="compare-row">
<div id="compare"><canvas id="compare-canvas"></canvas><input id="wipe" type="range" min="0" max="1000" value="500" aria-label="wipe position"></div>
<div id="readout"><table id="readout-table" class="kv"></table></div>
</div>
<div id="legend"></div>
<div id="panels"></div>
</section>
<section id="metrics-section"><h2>Metrics</h2><table id="metrics-table" class="rows"></table></section>
<section id="gate-section" hidden><h2>Gate</h2><table id="gate-table" class="rows"></table></section>
<section id="notes-section"><div id="notes"></div></section>
<section id="columns-section"><details><summary>Every column of this row</summary><table id="columns-table" class="kv"></table></details></section>
</main>
<script src="assets/common.js"></script>
<script src="assets/viewer.js"></script>
<script src="{truth}"></script>
<script src="{data}"></script>
</body>
</html>
)", fmt::arg("row", row), fmt::arg("truth", truthDataName(truth)), fmt::arg("data", rowDataName(row)));
}

}  // namespace fxt::report
