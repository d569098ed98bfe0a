// Data for the report's pages as script files: a page cannot fetch() or read pixels of a
// file:// URL in Chromium, but it can run a <script src>. Every string from scenes, specs and
// metadata reaches the page only as JSON inside such a file, escaped so that no byte of it can
// end the script or change how it parses; the page sets it with textContent, never as markup.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace fxt::report {

// `value` as a JavaScript expression: JSON (invalid UTF-8 replaced), with "</" written "<\/"
// and U+2028 / U+2029 as escapes (both are line breaks in older JavaScript).
std::string scriptSafeJson(const nlohmann::json& value);

// The whole text of a data script: `(window.FXT_DATA = window.FXT_DATA || []).push(<value>);`.
std::string dataScript(const nlohmann::json& value);

// Writes `text` to `path` (plain write: the report folder is swapped in whole by the writer).
// Throws fxt::Error naming the file on failure.
void writeReportFile(const std::filesystem::path& path, std::string_view text);

}  // namespace fxt::report
