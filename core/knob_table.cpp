#include "core/knob_table.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

namespace fxt {

using nlohmann::json;

namespace {

std::string numberText(double v) { return fmt::format("{}", v); }  // shortest round trip

std::string choicesText(const KnobInfo& k) {
  std::string out;
  for (const auto& c : k.choices) out += (out.empty() ? "" : ", ") + c;
  return out;
}

KnobValue choiceOf(const KnobInfo& k, const std::string& name, const std::string& where) {
  for (const auto& c : k.choices) {
    if (c == name) return c;
  }
  throw makeError("{}: '{}' is not a {}: expected one of {}", where, name, k.name, choicesText(k));
}

}  // namespace

std::string KnobInfo::flag() const {
  std::string out = "--" + name;
  for (char& c : out) c = c == '_' ? '-' : c;
  return out;
}

std::string KnobInfo::rangeText() const {
  std::string out;
  switch (kind) {
    case KnobKind::Boolean: out = "true or false"; break;
    case KnobKind::Choice: out = "one of " + choicesText(*this); break;
    case KnobKind::Integer:
    case KnobKind::Number:
      out = fmt::format("{}{}, {}{}", minExclusive ? "(" : "[", numberText(min), numberText(max),
                        maxExclusive ? ")" : "]");
      if (!unit.empty()) out += " " + unit;
      break;
  }
  if (!unsetWord.empty()) out += ", or " + unsetWord;
  return out;
}

KnobValue parseKnobJson(const KnobInfo& k, const json& v, const std::string& where) {
  if (!k.unsetWord.empty() && v.is_string() && v.get<std::string>() == k.unsetWord) return std::monostate{};
  const std::string orUnset = k.unsetWord.empty() ? "" : fmt::format(" or \"{}\"", k.unsetWord);
  switch (k.kind) {
    case KnobKind::Boolean:
      if (!v.is_boolean()) throw makeError("{}: expected true or false{}, got {}", where, orUnset, v.dump());
      return v.get<bool>();
    case KnobKind::Integer:
      if (!v.is_number_integer()) throw makeError("{}: expected an integer{}, got {}", where, orUnset, v.dump());
      if (v.is_number_unsigned() && v.get<std::uint64_t>() > std::uint64_t{INT64_MAX}) {
        throw makeError("{}: {} is out of range {}", where, v.dump(), k.rangeText());
      }
      return v.get<std::int64_t>();
    case KnobKind::Number:
      if (!v.is_number()) throw makeError("{}: expected a number{}, got {}", where, orUnset, v.dump());
      return v.get<double>();
    case KnobKind::Choice:
      if (!v.is_string()) throw makeError("{}: expected one of {}, got {}", where, choicesText(k), v.dump());
      return choiceOf(k, v.get<std::string>(), where);
  }
  throw InvariantError("unknown knob kind");
}

KnobValue parseKnobText(const KnobInfo& k, std::string_view text, const std::string& where) {
  if (!k.unsetWord.empty() && text == k.unsetWord) return std::monostate{};
  const std::string orUnset = k.unsetWord.empty() ? "" : fmt::format(" or {}", k.unsetWord);
  const char* first = text.data();
  const char* last = text.data() + text.size();
  switch (k.kind) {
    case KnobKind::Boolean:
      if (text == "true" || text == "on" || text == "1") return true;
      if (text == "false" || text == "off" || text == "0") return false;
      throw makeError("{}: expected true or false{}, got '{}'", where, orUnset, text);
    case KnobKind::Integer: {
      std::int64_t value = 0;
      const auto r = std::from_chars(first, last, value);
      if (r.ec != std::errc() || r.ptr != last) throw makeError("{}: expected an integer{}, got '{}'", where, orUnset, text);
      return value;
    }
    case KnobKind::Number: {
      double value = 0.0;
      const auto r = std::from_chars(first, last, value);
      if (r.ec == std::errc::result_out_of_range) throw makeError("{}: {} is out of range {}", where, text, k.rangeText());
      if (r.ec != std::errc() || r.ptr != last) throw makeError("{}: expected a number{}, got '{}'", where, orUnset, text);
      return value;
    }
    case KnobKind::Choice: return choiceOf(k, std::string(text), where);
  }
  throw InvariantError("unknown knob kind");
}

void checkKnobRange(const KnobInfo& k, const KnobValue& value, std::string_view effect) {
  if (std::holds_alternative<std::monostate>(value)) {
    if (k.unsetWord.empty()) throw InvariantError(fmt::format("{}: knob {} cannot be unset", effect, k.name));
    return;
  }
  double v = 0.0;
  if (const auto* i = std::get_if<std::int64_t>(&value)) {
    v = static_cast<double>(*i);
  } else if (const auto* d = std::get_if<double>(&value)) {
    v = *d;
  } else {
    return;  // booleans, and choices parsed from their list
  }
  // NaN fails every comparison, so the negated form rejects it too.
  const bool aboveMin = k.minExclusive ? v > k.min : v >= k.min;
  const bool belowMax = k.maxExclusive ? v < k.max : v <= k.max;
  if (!(aboveMin && belowMax)) {
    throw makeError("{}: {}: {} must be in {}", effect, k.name, knobValueText(k, value), k.rangeText());
  }
}

std::string knobValueText(const KnobInfo& k, const KnobValue& value) {
  return std::visit(
      [&](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::monostate>) {
          return k.unsetWord;
        } else if constexpr (std::is_same_v<T, bool>) {
          return v ? "true" : "false";
        } else if constexpr (std::is_same_v<T, double>) {
          return numberText(v);
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          return std::to_string(v);
        } else {
          return v;
        }
      },
      value);
}

json knobValueJson(const KnobValue& value) {
  return std::visit(
      [](const auto& v) -> json {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::monostate>) {
          return nullptr;
        } else {
          return v;
        }
      },
      value);
}

void hashKnobValue(ContentHash& h, const KnobValue& value) {
  h.value(static_cast<std::uint8_t>(value.index()));
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::string>) {
          h.text(v);
        } else if constexpr (std::is_same_v<T, double>) {
          h.value(v == 0.0 ? 0.0 : v);  // -0 and +0 are one setting
        } else if constexpr (!std::is_same_v<T, std::monostate>) {
          h.value(v);
        }
      },
      value);
}

}  // namespace fxt
