// Seeded mutations of JSON documents for the fuzz tests: a field deleted, a type swapped, an
// extreme number, a number as a string, a huge array, a path or control-character string, a
// change of magnitude; and text-level damage (a cut, a stray byte, a number too big to parse).
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace fxt::testing {

using Json = nlohmann::json;

// The standard fixes mt19937_64's sequence; the modulo keeps the choices portable (the
// standard distributions are not).
class Dice {
 public:
  explicit Dice(std::uint64_t seed) : rng_(seed) {}
  std::size_t operator()(std::size_t n) { return static_cast<std::size_t>(rng_() % n); }
  template <typename T>
  const T& pick(const std::vector<T>& v) {
    return v[(*this)(v.size())];
  }

 private:
  std::mt19937_64 rng_;
};

// Every value in the document, containers and leaves, by JSON pointer.
inline void collect(const Json& v, const Json::json_pointer& at, std::vector<Json::json_pointer>& out) {
  out.push_back(at);
  if (v.is_object()) {
    for (const auto& [key, child] : v.items()) collect(child, at / key, out);
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i) collect(v[i], at / i, out);
  }
}

inline const std::vector<Json>& extremeNumbers() {
  static const std::vector<Json> values = {
      0, -0.0, 1e-300, -1e-300, 5e-324, 1e308, -1e308, 1.7976931348623157e308, 3.5e38, -3.5e38,
      1e20, 1e7, -1e7, 1e6, 1e-6, 1e-7, 0.5, -1, 2147483648LL, -2147483649LL,
      9223372036854775807LL, std::numeric_limits<std::uint64_t>::max(), 16384, 16385, 179.5};
  return values;
}

inline const std::vector<Json>& injectedStrings() {
  static const std::vector<Json> values = {
      "../../x", "/etc/passwd", std::string("a\0b", 3), "a\nb", "%2e%2e/x", std::string(10000, 'a'),
      "\u202e", "C:\\x", "~/x", "$(touch /tmp/fxtruth-fuzz-pwned)", "", ".", "..",
      "NaN", "Infinity", "-Infinity", "1e400", "assets/suzanne/Suzanne.gltf",
      "../library/assets/boombox/BoomBox.gltf", "/dev/zero", "box", "sphere", "ao", "step"};
  return values;
}

inline Json otherType(const Json& v, Dice& dice) {
  const std::vector<Json> kinds = {Json("x"), Json(1), Json(true), Json(nullptr), Json::array(),
                                   Json::object(), Json::array({1, 2, 3}),
                                   Json::array({"a", "b"}), Json::object({{"x", 1}})};
  Json r = dice.pick(kinds);
  return r.type() == v.type() ? Json(nullptr) : r;
}

// One mutation of `doc` at a random place.
inline void mutate(Json& doc, Dice& dice) {
  std::vector<Json::json_pointer> where;
  collect(doc, Json::json_pointer(), where);
  const Json::json_pointer at = where[dice(where.size())];
  Json& v = doc[at];
  switch (dice(8)) {
    case 0: {  // delete a field or an element
      if (at.empty()) return;
      Json& parent = doc[at.parent_pointer()];
      if (parent.is_object()) {
        parent.erase(at.back());
      } else if (parent.is_array()) {
        parent.erase(static_cast<std::size_t>(std::stoul(at.back())));
      }
      return;
    }
    case 1:
      v = otherType(v, dice);
      return;
    case 2:
      if (v.is_array() && !v.empty() && dice(2) == 0) {
        v[dice(v.size())] = dice.pick(extremeNumbers());
      } else {
        v = dice.pick(extremeNumbers());
      }
      return;
    case 3:
      v = dice.pick(injectedStrings());
      return;
    case 4: {  // a huge array: many numbers, or many copies of an element
      Json big = Json::array();
      if (v.is_array() && !v.empty() && v[0].is_object() && !v[0].contains("gltf")) {
        for (int i = 0; i < 200; ++i) big.push_back(v[0]);
      } else {
        for (int i = 0; i < 20000; ++i) big.push_back(i % 7 == 0 ? 1e308 : 0.25 * i);
      }
      v = std::move(big);
      return;
    }
    case 5:  // an array of the wrong arity
      if (v.is_array()) {
        v.push_back(dice.pick(extremeNumbers()));
      } else {
        v = Json::array({v});
      }
      return;
    default: {  // a plausible change of magnitude, which often still loads
      static const std::vector<double> factors = {-1.0, 0.0, 0.5, 2.0, 10.0, 1e3, 1e6, 1e-3};
      Json* n = &v;
      if (v.is_array() && !v.empty()) n = &v[dice(v.size())];
      if (n->is_number_float()) {
        *n = n->get<double>() * dice.pick(factors);
      } else if (n->is_number()) {
        const double d = n->get<double>() * dice.pick(factors);
        // An integer stays one where it fits (converting a larger double is undefined).
        if (std::abs(d) < 9e18) {
          *n = static_cast<long long>(d);
        } else {
          *n = d;
        }
      } else {
        *n = dice.pick(extremeNumbers());
      }
      return;
    }
  }
}

// Text-level damage the JSON tree cannot express: a cut, a stray byte, a number too big.
inline std::string damageText(std::string text, Dice& dice) {
  switch (dice(4)) {
    case 0:
      return text.substr(0, dice(text.size() + 1));
    case 1:
      text[dice(text.size())] = static_cast<char>(dice(256));
      return text;
    case 2: {
      const auto colon = text.find(':', dice(text.size()));
      if (colon != std::string::npos) text.insert(colon + 1, " 1e400, \"pad\":");
      return text;
    }
    default:
      return text + std::string(dice(4), '}');
  }
}

}  // namespace fxt::testing
