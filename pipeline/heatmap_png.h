// Heatmap pictures for people: a plane of non-negative values as a magma PNG over [0, max]
// with a colorbar under it and masked (non-finite) pixels grey. The gate's |candidate -
// baseline| maps and the run's |error| previews (effect_rows.cpp) both use it.
#pragma once

#include <array>
#include <filesystem>
#include <span>
#include <string>

namespace fxt {

// matplotlib's magma (van der Walt and Smith 2015) in sRGB, t in [0, 1].
std::array<float, 3> magma(double t);

// `values` (width x height, row 0 on top) over [0, max]; `what` names the quantity in the
// PNG's "fxtruth.heatmap" text ("|error|" -> "|error|, 0 (left of the bar) to 0.2 (right)").
void writeHeatmapPng(std::span<const float> values, int width, int height, double max, const std::string& what,
                     const std::filesystem::path& path);

}  // namespace fxt
