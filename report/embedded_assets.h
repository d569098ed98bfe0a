// The report's static files (Vega bundled from Debian's libjs-vega, the report's scripts and
// styles), compiled into the library by report/embed_assets.cmake.
#pragma once

#include <span>
#include <string_view>

namespace fxt::report {

struct EmbeddedAsset {
  std::string_view path;   // relative to the report folder: "assets/vega.js"
  std::string_view bytes;
};

std::span<const EmbeddedAsset> embeddedAssets();

}  // namespace fxt::report
