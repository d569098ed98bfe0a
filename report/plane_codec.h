// Pixel planes for the page: float16 (what the viewer's readout shows, to about 3 significant
// digits; NaN stays NaN, so masked pixels stay masked), zlib-deflated (the page inflates it
// with the browser's DecompressionStream("deflate")), base64 in a JSON string.
#pragma once

#include <nlohmann/json.hpp>

#include <span>
#include <string>
#include <vector>

namespace fxt::report {

// {"w", "h", "enc": "f16-deflate-b64", "data"}. Row 0 is the top row, as in fxt::Image.
nlohmann::json encodePlane(std::span<const float> values, int width, int height);

// The inverse, for tests: the float16 values back as float.
std::vector<float> decodePlane(const nlohmann::json& plane);

// What float16 makes of `value` (the readout's value for a pixel).
float roundToHalf(float value);

}  // namespace fxt::report
