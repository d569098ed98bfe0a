// The report's HTML pages: fixed markup that loads the assets and data scripts; nothing from
// the run is ever written into them (it all comes in as JSON through the data scripts).
#pragma once

#include <cstddef>
#include <string>

namespace fxt::report {

// File names, relative to the report folder.
std::string rowPageName(std::size_t row);          // "row-0007.html"
std::string rowDataName(std::size_t row);          // "data/row-0007.js"
std::string truthDataName(std::size_t truth);      // "data/truth-003.js"
inline constexpr const char* kOverviewPage = "index.html";
inline constexpr const char* kOverviewData = "data/overview.js";

std::string overviewPageHtml();
std::string rowPageHtml(std::size_t row, std::size_t truth);

}  // namespace fxt::report
