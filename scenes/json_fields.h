// Reading a JSON object field by field with defaults, so that every error names the file and
// the field path ("cornell.scene.json: objects[2].size"), and keys nobody read are reported
// rather than ignored (a typo in a manifest must not silently fall back to a default).
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/math.h"

namespace fxt {

class JsonFields {
 public:
  // `where` is the file plus the path of this object, e.g. "a.scene.json: camera".
  JsonFields(const nlohmann::json& object, std::string where);

  [[nodiscard]] bool has(const std::string& key) const;
  [[nodiscard]] std::string at(const std::string& key) const;  // "file: path.key"

  // Each reader marks the key as used; a missing optional key returns the default.
  double number(const std::string& key, std::optional<double> fallback = std::nullopt);
  int integer(const std::string& key, std::optional<int> fallback = std::nullopt);
  bool boolean(const std::string& key, std::optional<bool> fallback = std::nullopt);
  std::string string(const std::string& key, std::optional<std::string> fallback = std::nullopt);
  dvec2 vector2(const std::string& key, std::optional<dvec2> fallback = std::nullopt);
  dvec3 vector3(const std::string& key, std::optional<dvec3> fallback = std::nullopt);
  std::vector<double> numbers(const std::string& key,
                              std::optional<std::vector<double>> fallback = std::nullopt);
  // The raw value (object or array) for nested reading; nullptr when absent and optional.
  const nlohmann::json* value(const std::string& key, bool required = false);

  // Throws fxt::Error listing keys that were present but never read.
  void rejectUnknown() const;

 private:
  const nlohmann::json* find(const std::string& key, bool required);
  std::vector<double> numberArray(const nlohmann::json& v, const std::string& key,
                                  std::size_t expected) const;

  const nlohmann::json& object_;
  std::string where_;
  std::set<std::string> used_;
};

// The JSON type of `v` in words ("a string", "an array"), for messages.
std::string jsonTypeName(const nlohmann::json& v);

}  // namespace fxt
