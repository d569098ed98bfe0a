#include "scenes/json_fields.h"

#include <cmath>

#include "core/error.h"

namespace fxt {

std::string jsonTypeName(const nlohmann::json& v) {
  switch (v.type()) {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::object:
      return "an object";
    case nlohmann::json::value_t::array:
      return "an array";
    case nlohmann::json::value_t::string:
      return "a string";
    case nlohmann::json::value_t::boolean:
      return "a boolean";
    default:
      return "a number";
  }
}

JsonFields::JsonFields(const nlohmann::json& object, std::string where)
    : object_(object), where_(std::move(where)) {
  if (!object_.is_object()) {
    throw makeError("{}: expected an object, got {}", where_, jsonTypeName(object_));
  }
}

bool JsonFields::has(const std::string& key) const { return object_.contains(key); }

std::string JsonFields::at(const std::string& key) const {
  // "file: path" + ".key", or "file" + ": key" at the top level.
  return where_.find(": ") == std::string::npos ? where_ + ": " + key : where_ + "." + key;
}

const nlohmann::json* JsonFields::find(const std::string& key, bool required) {
  used_.insert(key);
  auto it = object_.find(key);
  if (it == object_.end()) {
    if (required) throw makeError("{}: required field is missing", at(key));
    return nullptr;
  }
  return &*it;
}

const nlohmann::json* JsonFields::value(const std::string& key, bool required) {
  return find(key, required);
}

double JsonFields::number(const std::string& key, std::optional<double> fallback) {
  const auto* v = find(key, !fallback);
  if (!v) return *fallback;
  if (!v->is_number()) throw makeError("{}: expected a number, got {}", at(key), jsonTypeName(*v));
  const double d = v->get<double>();
  if (!std::isfinite(d)) throw makeError("{}: expected a finite number", at(key));
  return d;
}

int JsonFields::integer(const std::string& key, std::optional<int> fallback) {
  const auto* v = find(key, !fallback);
  if (!v) return *fallback;
  if (!v->is_number_integer()) {
    throw makeError("{}: expected an integer, got {}", at(key),
                    v->is_number() ? v->dump() : jsonTypeName(*v));
  }
  const auto i = v->get<long long>();
  if (i < -(1LL << 31) || i >= (1LL << 31)) throw makeError("{}: {} is out of range", at(key), i);
  return static_cast<int>(i);
}

bool JsonFields::boolean(const std::string& key, std::optional<bool> fallback) {
  const auto* v = find(key, !fallback);
  if (!v) return *fallback;
  if (!v->is_boolean()) throw makeError("{}: expected true or false, got {}", at(key), jsonTypeName(*v));
  return v->get<bool>();
}

std::string JsonFields::string(const std::string& key, std::optional<std::string> fallback) {
  const auto* v = find(key, !fallback);
  if (!v) return *fallback;
  if (!v->is_string()) throw makeError("{}: expected a string, got {}", at(key), jsonTypeName(*v));
  return v->get<std::string>();
}

std::vector<double> JsonFields::numberArray(const nlohmann::json& v, const std::string& key,
                                            std::size_t expected) const {
  const std::string want =
      expected ? fmt::format("an array of {} numbers", expected) : std::string("an array of numbers");
  if (!v.is_array()) throw makeError("{}: expected {}, got {}", at(key), want, jsonTypeName(v));
  if (expected && v.size() != expected) {
    throw makeError("{}: expected {}, got {} elements", at(key), want, v.size());
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number()) {
      throw makeError("{}[{}]: expected a number, got {}", at(key), i, jsonTypeName(v[i]));
    }
    out.push_back(v[i].get<double>());
    if (!std::isfinite(out.back())) throw makeError("{}[{}]: expected a finite number", at(key), i);
  }
  return out;
}

dvec2 JsonFields::vector2(const std::string& key, std::optional<dvec2> fallback) {
  const auto* v = find(key, !fallback);
  if (!v) return *fallback;
  auto a = numberArray(*v, key, 2);
  return {a[0], a[1]};
}

dvec3 JsonFields::vector3(const std::string& key, std::optional<dvec3> fallback) {
  const auto* v = find(key, !fallback);
  if (!v) return *fallback;
  auto a = numberArray(*v, key, 3);
  return {a[0], a[1], a[2]};
}

std::vector<double> JsonFields::numbers(const std::string& key,
                                        std::optional<std::vector<double>> fallback) {
  const auto* v = find(key, !fallback);
  if (!v) return *fallback;
  return numberArray(*v, key, 0);
}

void JsonFields::rejectUnknown() const {
  std::string unknown;
  for (const auto& [key, _] : object_.items()) {
    if (!used_.count(key)) unknown += (unknown.empty() ? "" : ", ") + ("'" + key + "'");
  }
  if (!unknown.empty()) throw makeError("{}: unknown field(s) {}", where_, unknown);
}

}  // namespace fxt
