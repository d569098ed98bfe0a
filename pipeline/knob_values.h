// Typed reads of one knob's JSON value, with errors that name the knob ("ao[1].taps: expected
// an integer, got \"8\""). Shared by the knob maps of every effect.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "core/error.h"

namespace fxt::knob {

inline double number(const nlohmann::json& v, const std::string& at) {
  if (!v.is_number()) throw makeError("{}: expected a number, got {}", at, v.dump());
  return v.get<double>();
}

inline int integer(const nlohmann::json& v, const std::string& at) {
  if (!v.is_number_integer()) throw makeError("{}: expected an integer, got {}", at, v.dump());
  return v.get<int>();
}

inline std::string text(const nlohmann::json& v, const std::string& at) {
  if (!v.is_string()) throw makeError("{}: expected a string, got {}", at, v.dump());
  return v.get<std::string>();
}

inline bool flag(const nlohmann::json& v, const std::string& at) {
  if (!v.is_boolean()) throw makeError("{}: expected true or false, got {}", at, v.dump());
  return v.get<bool>();
}

}  // namespace fxt::knob
