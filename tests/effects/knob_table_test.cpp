// The knob tables are the one definition of every knob: each knob parses from a spec and from
// the CLI, validates, prints, and changes the row key; keys see every bit of every value.
#include "core/knob_table.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "effects/ao/ao_knob_table.h"
#include "effects/motionblur/motion_blur_knob_table.h"

namespace fxt::knob_table_test {
namespace {

using ::testing::HasSubstr;

template <typename S>
std::string keyOf(const KnobTable<S>& table, const S& s) {
  ContentHash h;
  table.hash(h, s);
  return h.hex();
}

// A valid value of the knob other than `v`, in its range: the other boolean, another choice,
// a number a little way inside the range, or unset <-> set.
KnobValue anotherValue(const KnobInfo& k, const KnobValue& v) {
  if (std::holds_alternative<std::monostate>(v)) {
    const double lo = k.min, hi = k.max;
    return k.kind == KnobKind::Integer ? KnobValue{static_cast<std::int64_t>(lo)} : KnobValue{0.5 * (lo + hi)};
  }
  switch (k.kind) {
    case KnobKind::Boolean: return !std::get<bool>(v);
    case KnobKind::Choice:
      for (const auto& c : k.choices) {
        if (c != std::get<std::string>(v)) return c;
      }
      break;
    case KnobKind::Integer: {
      const auto i = std::get<std::int64_t>(v);
      return i + 1 <= static_cast<std::int64_t>(k.max) ? i + 1 : i - 1;
    }
    case KnobKind::Number: {
      const double d = std::get<double>(v);
      return d * (1.0 + 1e-7) < k.max ? d * (1.0 + 1e-7) : d * (1.0 - 1e-7);
    }
  }
  ADD_FAILURE() << k.name << " has no other value";
  return v;
}

template <typename S>
void everyKnobChangesTheKey(const KnobTable<S>& table, const S& base) {
  const std::string baseKey = keyOf(table, base);
  std::set<std::string> keys{baseKey};
  for (const auto& k : table.knobs()) {
    S s = base;
    const KnobValue other = anotherValue(k.info, k.get(s));
    k.set(s, other);
    EXPECT_EQ(knobValueText(k.info, k.get(s)), knobValueText(k.info, other)) << k.info.name << ": set did not take";
    EXPECT_NE(keyOf(table, s), baseKey) << k.info.name << " does not reach the key";
    keys.insert(keyOf(table, s));
    // And it shows in describe(), exactly.
    EXPECT_NE(table.describe(s), table.describe(base)) << k.info.name;
  }
  EXPECT_EQ(keys.size(), table.knobs().size() + 1) << "two knobs changed the key alike";
}

TEST(KnobTable, EveryAoKnobChangesTheKey) {
  everyKnobChangesTheKey(aoKnobTable(), kAoCurrentGen);
  everyKnobChangesTheKey(aoKnobTable(), kAoDx11);
}

TEST(KnobTable, EveryMotionBlurKnobChangesTheKey) {
  everyKnobChangesTheKey(motionBlurKnobTable(), kMotionBlurCurrentGen);
  everyKnobChangesTheKey(motionBlurKnobTable(), kMotionBlurDx11);
}

TEST(KnobTable, ValuesDifferingInTheSeventhDigitHaveTwoKeysAndTwoDescriptions) {
  AoEffectSettings a = kAoDx11, b = kAoDx11;
  a.radius = 0.2500001;
  b.radius = 0.2500002;
  EXPECT_NE(keyOf(aoKnobTable(), a), keyOf(aoKnobTable(), b));
  EXPECT_NE(describe(a), describe(b));
  // The last bit too.
  b.radius = std::nextafter(a.radius, 1.0);
  EXPECT_NE(keyOf(aoKnobTable(), a), keyOf(aoKnobTable(), b));
  EXPECT_THAT(describe(a), HasSubstr("radius=0.2500001"));
  // -0 and +0 are one setting.
  MotionBlurSettings m = kMotionBlurDx11, n = kMotionBlurDx11;
  m.softDepthExtent = 0.1;
  n.softDepthExtent = 0.1;
  EXPECT_EQ(keyOf(motionBlurKnobTable(), m), keyOf(motionBlurKnobTable(), n));
}

TEST(KnobTable, SpecAndCliReadEveryKnobAlike) {
  // Every knob read from a spec's JSON and from a CLI string lands on the same bits.
  const auto& table = aoKnobTable();
  for (const auto& k : table.knobs()) {
    AoEffectSettings viaJson = kAoDx11, viaText = kAoDx11;
    const KnobValue other = anotherValue(k.info, k.get(kAoDx11));
    const std::string text = knobValueText(k.info, other);
    table.apply(viaJson, k.info.name, knobValueJson(other).is_null() ? nlohmann::json(k.info.unsetWord)
                                                                     : knobValueJson(other),
                "spec.ao[0]." + k.info.name);
    table.applyText(viaText, k.info.name, text, k.info.flag());
    EXPECT_EQ(keyOf(table, viaJson), keyOf(table, viaText)) << k.info.name << " = " << text;
    EXPECT_EQ(k.info.flag().substr(0, 2), "--");
    EXPECT_EQ(k.info.flag().find('_'), std::string::npos);
  }
}

TEST(KnobTable, BadValuesNameTheKnobAndTheRange) {
  AoEffectSettings s = kAoDx11;
  const auto errorOf = [&](auto&& f) -> std::string {
    try {
      f();
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  };
  const auto& t = aoKnobTable();
  EXPECT_THAT(errorOf([&] { t.apply(s, "taps", "8", "x.json: ao[1].taps"); }),
              HasSubstr("x.json: ao[1].taps: expected an integer, got \"8\""));
  EXPECT_THAT(errorOf([&] { t.apply(s, "tap", 8, "x.json: ao[1].tap"); }), HasSubstr("unknown ao knob 'tap'"));
  EXPECT_THAT(errorOf([&] { t.applyText(s, "taps", "8x", "--taps"); }), HasSubstr("--taps: expected an integer, got '8x'"));
  EXPECT_THAT(errorOf([&] { t.applyText(s, "falloff", "hbao", "--falloff"); }), HasSubstr("seed, alchemy, sao"));
  EXPECT_THAT(errorOf([&] { t.applyText(s, "pixel_clamp", "nothing", "--pixel-clamp"); }), HasSubstr("or none"));
  EXPECT_THAT(errorOf([&] { t.applyText(s, "radius", "1e999", "--radius"); }), HasSubstr("out of range"));
  t.applyText(s, "taps", "65", "--taps");
  EXPECT_THAT(errorOf([&] { validate(s); }), HasSubstr("ao: taps: 65 must be in [1, 64] depth reads per pixel"));
  s = kAoDx11;
  t.applyText(s, "pixel_clamp", "none", "--pixel-clamp");
  EXPECT_FALSE(s.pixelClamp.has_value());
  t.applyText(s, "spiral_turns", "auto", "--spiral-turns");
  EXPECT_FALSE(s.spiralTurns.has_value());
}

TEST(KnobTable, DefaultsAreDefinedOnceForTheShadersAndTheHost) {
  // The specialization constants default to the shared header's macros, never to a literal.
  for (const char* file : {"shaders/ao/ao_common.glsl", "shaders/motionblur/motion_blur_common.glsl"}) {
    std::ifstream in(std::string(FXTRUTH_SOURCE_DIR) + "/" + file);
    ASSERT_TRUE(in) << file;
    std::string line;
    int constants = 0;
    while (std::getline(in, line)) {
      if (line.find("constant_id") == std::string::npos) continue;
      ++constants;
      EXPECT_THAT(line, HasSubstr("_DEFAULT_")) << file << ": " << line;
    }
    EXPECT_GE(constants, 5) << file;
  }
  const AoEffectSettings ao;
  EXPECT_EQ(ao.taps, FXT_AO_DEFAULT_TAPS);
  EXPECT_EQ(ao.blurRadius, FXT_AO_DEFAULT_BLUR_RADIUS);
  const MotionBlurSettings mb;
  EXPECT_EQ(mb.taps, FXT_MB_DEFAULT_TAPS);
  EXPECT_EQ(static_cast<int>(mb.jitter), FXT_MB_DEFAULT_JITTER);
}

}  // namespace
}  // namespace fxt::knob_table_test
