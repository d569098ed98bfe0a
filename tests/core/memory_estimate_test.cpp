// The memory budget: sizes parse as documented, a job over budget is refused with its estimate
// and its parts in the message, and what the process already holds counts against it.
#include "core/memory_estimate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>

#include "core/error.h"

namespace fxt::memory_estimate_test {
namespace {

using ::testing::HasSubstr;

TEST(MemoryBudget, SizesParseInPowersOf1024) {
  EXPECT_EQ(parseByteSize("123456", "x"), 123456u);
  EXPECT_EQ(parseByteSize("512M", "x"), 512ull << 20);
  EXPECT_EQ(parseByteSize("8G", "x"), 8ull << 30);
  EXPECT_EQ(parseByteSize("8g", "x"), 8ull << 30);
  EXPECT_EQ(parseByteSize("8GiB", "x"), 8ull << 30);
  EXPECT_EQ(parseByteSize("2T", "x"), 2ull << 40);
  EXPECT_EQ(parseByteSize("64KB", "x"), 64ull << 10);
  for (const char* bad : {"", "G", "8X", "8 G", "-1G", "1.5G", "99999999999999999T"}) {
    EXPECT_THROW((void)parseByteSize(bad, "FXTRUTH_MEMORY_BUDGET"), Error) << bad;
  }
  try {
    (void)parseByteSize("lots", "FXTRUTH_MEMORY_BUDGET");
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("FXTRUTH_MEMORY_BUDGET"));
    EXPECT_THAT(e.what(), HasSubstr("'lots'"));
  }
}

TEST(MemoryBudget, AJobOverBudgetIsRefusedWithItsEstimate) {
  const MemoryEstimate job = gbufferMemory({16384, 16384});
  EXPECT_EQ(job.bytes(), 14ull * 4 * 16384 * 16384);  // 14 float planes
  MemoryBudget budget{8ull << 30, 100ull << 20, "a test budget"};
  try {
    requireMemory(job, budget);
    ADD_FAILURE() << "not refused";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("G-buffer at 16384x16384 needs about 14.0 GiB"));
    EXPECT_THAT(e.what(), HasSubstr("14 float planes"));
    EXPECT_THAT(e.what(), HasSubstr("7.9 GiB is left"));
    EXPECT_THAT(e.what(), HasSubstr("a test budget"));
    EXPECT_THAT(e.what(), HasSubstr("FXTRUTH_MEMORY_BUDGET"));
  }
  EXPECT_NO_THROW(requireMemory(gbufferMemory({1920, 1080}), budget));
  // What the process holds counts: 14 GiB held of 16 leaves no room for 14 more.
  budget = {16ull << 30, 14ull << 30, "a test budget"};
  EXPECT_THROW(requireMemory(job, budget), Error);
  budget.held = 1ull << 30;
  EXPECT_NO_THROW(requireMemory(job, budget));
}

TEST(MemoryBudget, EstimatesAddTheirParts) {
  const ivec2 r{1000, 500};
  const MemoryEstimate hf = aoTruthMemory(r, 2, 4096, true, 4);
  const MemoryEstimate rt = aoTruthMemory(r, 2, 4096, false, 4);
  EXPECT_EQ(hf.bytes() - rt.bytes(), gbufferMemory(r).bytes());  // the height field reads a G-buffer
  EXPECT_EQ(rt.bytes(), 2ull * 3 * 4 * 500000 + 4096ull * 32 * 4);
  EXPECT_GT(mbTruthMemory(r, 4096, true, 4).bytes(), mbTruthMemory(r, 4096, false, 4).bytes());
  MemoryEstimate scene{"sweep scene", {}};
  scene.add(gbufferMemory(r)).add(rt).add(aoShaderRunMemory(r));
  EXPECT_EQ(scene.bytes(), gbufferMemory(r).bytes() + rt.bytes() + aoShaderRunMemory(r).bytes());
  EXPECT_THAT(scene.describe(), HasSubstr("AO truth at 1000x500, 2 radius image(s)"));
}

TEST(MemoryBudget, TheEnvironmentSetsTheBudget) {
  const char* outer = std::getenv("FXTRUTH_MEMORY_BUDGET");
  const std::string saved = outer ? outer : "";
  ::setenv("FXTRUTH_MEMORY_BUDGET", "3G", 1);
  const MemoryBudget set = currentMemoryBudget();
  EXPECT_EQ(set.limit, 3ull << 30);
  EXPECT_THAT(set.source, HasSubstr("FXTRUTH_MEMORY_BUDGET=3G"));
  EXPECT_GT(set.held, 0u);  // this process is resident
  EXPECT_THROW(requireMemory(gbufferMemory({16384, 16384})), Error);
  ::setenv("FXTRUTH_MEMORY_BUDGET", "three gigabytes", 1);
  EXPECT_THROW((void)currentMemoryBudget(), Error);
  ::unsetenv("FXTRUTH_MEMORY_BUDGET");
  const MemoryBudget available = currentMemoryBudget();
  EXPECT_GT(available.limit, available.held);  // MemAvailable is read on Linux
  EXPECT_THAT(available.source, HasSubstr("available now"));
  if (outer) ::setenv("FXTRUTH_MEMORY_BUDGET", saved.c_str(), 1);
}

}  // namespace
}  // namespace fxt::memory_estimate_test
