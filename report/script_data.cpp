#include "report/script_data.h"

#include <fstream>

#include "core/error.h"

namespace fxt::report {

std::string scriptSafeJson(const nlohmann::json& value) {
  const std::string json = value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(json.size() + json.size() / 64);
  for (std::size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (c == '<' && i + 1 < json.size() && (json[i + 1] == '/' || json[i + 1] == '!')) {
      // "</script" or "<!--" inside a string: both are inside JSON strings here, where "\/"
      // and "\u0021" mean the same characters.
      out += json[i + 1] == '/' ? "<\\/" : "<\\u0021";
      ++i;
    } else if (c == '\xE2' && i + 2 < json.size() && json[i + 1] == '\x80' &&
               (json[i + 2] == '\xA8' || json[i + 2] == '\xA9')) {
      out += json[i + 2] == '\xA8' ? "\\u2028" : "\\u2029";
      i += 2;
    } else {
      out += c;
    }
  }
  return out;
}

std::string dataScript(const nlohmann::json& value) {
  return "(window.FXT_DATA = window.FXT_DATA || []).push(" + scriptSafeJson(value) + ");\n";
}

void writeReportFile(const std::filesystem::path& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw makeError("report: cannot write {}", path.string());
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) throw makeError("report: writing {} failed (disk full?)", path.string());
}

}  // namespace fxt::report
