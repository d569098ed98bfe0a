#include "core/memory_estimate.h"

#include <fmt/format.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <thread>

#include "core/error.h"

namespace fxt {

namespace {

constexpr std::uint64_t kFloat = sizeof(float);
constexpr std::uint64_t kUnbounded = std::numeric_limits<std::uint64_t>::max();

std::uint64_t pixels(ivec2 r) {
  return static_cast<std::uint64_t>(std::max(r.x, 0)) * static_cast<std::uint64_t>(std::max(r.y, 0));
}

std::string at(const char* job, ivec2 r) { return fmt::format("{} at {}x{}", job, r.x, r.y); }

// Per worker, the largest round of a point's samples: after the doubling, vector capacity
// holds at most maxSamples entries of a 24-byte vector (direction or color) and an 8-byte
// scalar (hit distance or shutter time).
std::uint64_t sampleState(int maxSamples, unsigned workers) {
  return static_cast<std::uint64_t>(std::max(maxSamples, 1)) * (24 + 8) * std::max(workers, 1u);
}

std::optional<std::uint64_t> readNumber(const char* path) {
  std::ifstream in(path);
  std::string word;
  if (!(in >> word) || word.empty() || !std::isdigit(static_cast<unsigned char>(word[0]))) return std::nullopt;
  return std::strtoull(word.c_str(), nullptr, 10);
}

// "field value" lines (memory.stat) or "Field: value kB" lines (/proc/meminfo).
std::optional<std::uint64_t> readField(const char* path, const std::string& field) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string name;
    std::uint64_t value = 0;
    if (words >> name >> value && (name == field || name == field + ":")) {
      std::string unit;
      return words >> unit && unit == "kB" ? value * 1024 : value;
    }
  }
  return std::nullopt;
}

// What a cgroup memory limit leaves (v2, then v1): the limit minus usage, page cache the
// kernel can drop counted as free. nullopt without a limit.
std::optional<std::uint64_t> cgroupRemaining() {
  struct Files {
    const char* limit;
    const char* usage;
    const char* stat;
    const char* inactiveFile;
  };
  for (const Files& f : {Files{"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory.current",
                               "/sys/fs/cgroup/memory.stat", "inactive_file"},
                         Files{"/sys/fs/cgroup/memory/memory.limit_in_bytes",
                               "/sys/fs/cgroup/memory/memory.usage_in_bytes",
                               "/sys/fs/cgroup/memory/memory.stat", "total_inactive_file"}}) {
    const auto limit = readNumber(f.limit);  // "max" (v2) reads as none
    const auto usage = readNumber(f.usage);
    if (!limit || !usage || *limit >= (std::uint64_t{1} << 60)) continue;  // v1's "no limit" is ~2^63
    const std::uint64_t used = *usage - std::min(*usage, readField(f.stat, f.inactiveFile).value_or(0));
    return *limit > used ? *limit - used : 0;
  }
  return std::nullopt;
}

std::uint64_t residentBytes() {
  std::ifstream in("/proc/self/statm");
  std::uint64_t size = 0, resident = 0;
  if (!(in >> size >> resident)) return 0;
  return resident * static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));
}

}  // namespace

std::uint64_t MemoryEstimate::bytes() const {
  std::uint64_t total = 0;
  for (const auto& [_, b] : parts) total += b;
  return total;
}

std::string MemoryEstimate::describe() const {
  std::string list;
  for (const auto& [what, b] : parts) list += fmt::format("{}{}: {}", list.empty() ? "" : "; ", what, formatBytes(b));
  return fmt::format("{} ({})", formatBytes(bytes()), list);
}

MemoryEstimate& MemoryEstimate::add(const MemoryEstimate& other) {
  for (const auto& [what, b] : other.parts) parts.emplace_back(other.job + ", " + what, b);
  return *this;
}

unsigned defaultWorkers() {
  cpu_set_t set;
  if (::sched_getaffinity(0, sizeof(set), &set) == 0) return static_cast<unsigned>(std::max(CPU_COUNT(&set), 1));
  return std::max(std::thread::hardware_concurrency(), 1u);
}

MemoryEstimate gbufferMemory(ivec2 r) {
  return {at("G-buffer", r), {{"G-buffer image, 14 float planes", 14 * kFloat * pixels(r)}}};
}

MemoryEstimate aoTruthMemory(ivec2 r, std::size_t radii, int maxSamples, bool heightField, unsigned workers) {
  MemoryEstimate e{at(heightField ? "height-field AO reference" : "AO truth", r), {}};
  if (heightField) e.parts.emplace_back("G-buffer image, 14 float planes", 14 * kFloat * pixels(r));
  e.parts.emplace_back(fmt::format("{} radius image(s), 3 float planes each", radii), radii * 3 * kFloat * pixels(r));
  e.parts.emplace_back(fmt::format("sample state of {} workers at {} samples", workers, maxSamples),
                       sampleState(maxSamples, workers));
  return e;
}

MemoryEstimate mbTruthMemory(ivec2 r, int maxSamples, bool integrated, unsigned workers) {
  MemoryEstimate e{at("motion-blur truth", r), {{"sharp frame, 14 float planes", 14 * kFloat * pixels(r)}}};
  if (integrated) {
    e.parts.emplace_back("shutter average, 8 float planes", 8 * kFloat * pixels(r));
    e.parts.emplace_back(fmt::format("sample state of {} workers at {} samples", workers, maxSamples),
                         sampleState(maxSamples, workers));
  }
  return e;
}

MemoryEstimate aoShaderRunMemory(ivec2 r) {
  // Floats per pixel, from effects/ao/ao_effect.cpp: inputs (depth 1, normals 3), their
  // stored formats (1 + 4), GPU images (depth 1, normals in 4, depth atlas <= 2, normals 4,
  // gathered 2, two blur passes 2 + 2), upload staging (1 + 4), readback and result (2 + 2 +
  // 2 + the image's 2).
  const std::uint64_t p = pixels(r);
  return {at("AO shader run", r),
          {{"inputs and their formats, 9 floats", 9 * kFloat * p},
           {"GPU images, 17 floats", 17 * kFloat * p},
           {"staging and readback, 13 floats", 13 * kFloat * p}}};
}

MemoryEstimate mbShaderRunMemory(ivec2 r) {
  // Floats per pixel, from effects/motionblur/motion_blur_effect.cpp: inputs (color 4,
  // velocity 2, depth 1), GPU images (color 4, velocity 2, depth 1, packed 4, output 4; the
  // tile images are per tile), upload staging (4 + 2 + 1), readback and result (4 + 4 + the
  // image's 3).
  const std::uint64_t p = pixels(r);
  return {at("motion-blur shader run", r),
          {{"inputs, 7 floats", 7 * kFloat * p},
           {"GPU images, 15 floats", 15 * kFloat * p},
           {"staging and readback, 18 floats", 18 * kFloat * p}}};
}

MemoryBudget currentMemoryBudget() {
  MemoryBudget budget;
  budget.held = residentBytes();
  if (const char* env = std::getenv("FXTRUTH_MEMORY_BUDGET"); env && *env) {
    budget.limit = parseByteSize(env, "FXTRUTH_MEMORY_BUDGET");
    budget.source = fmt::format("FXTRUTH_MEMORY_BUDGET={}", env);
    return budget;
  }
  std::optional<std::uint64_t> available = readField("/proc/meminfo", "MemAvailable");
  std::string source = "MemAvailable in /proc/meminfo";
  if (const auto cgroup = cgroupRemaining(); cgroup && (!available || *cgroup < *available)) {
    available = cgroup;
    source = "what the cgroup's memory limit leaves";
  }
  if (!available) {
    budget.limit = kUnbounded;
    budget.source = "no limit known (no /proc/meminfo)";
    return budget;
  }
  budget.limit = budget.held + *available;
  budget.source = fmt::format("{} available now, {}", formatBytes(*available), source);
  return budget;
}

void requireMemory(const MemoryEstimate& estimate, const MemoryBudget& budget) {
  const std::uint64_t need = estimate.bytes();
  if (budget.limit == kUnbounded || (budget.held <= budget.limit && need <= budget.limit - budget.held)) return;
  throw makeError("{} needs about {}, but {} is left of the memory budget ({}; the process holds {}). "
                  "Lower the resolution or the sample budget, or set FXTRUTH_MEMORY_BUDGET (e.g. 64G) "
                  "if more memory is really there",
                  estimate.job, estimate.describe(),
                  formatBytes(budget.limit > budget.held ? budget.limit - budget.held : 0), budget.source,
                  formatBytes(budget.held));
}

void requireMemory(const MemoryEstimate& estimate) { requireMemory(estimate, currentMemoryBudget()); }

std::uint64_t parseByteSize(const std::string& text, const std::string& what) {
  std::size_t end = 0;
  while (end < text.size() && std::isdigit(static_cast<unsigned char>(text[end]))) ++end;
  std::string unit = text.substr(end);
  for (char& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (unit.size() > 1 && unit.back() == 'B') unit.pop_back();  // "8GB", "8GiB"
  if (unit.size() > 1 && unit.back() == 'I') unit.pop_back();
  const std::string units = "KMGT";
  const auto shift = unit.empty() ? std::string::npos : units.find(unit);
  if (end == 0 || end > 15 || (!unit.empty() && (unit.size() != 1 || shift == std::string::npos))) {
    throw makeError("{}: expected a size in bytes such as 8G, 512M or 1000000, got '{}'", what, text);
  }
  const std::uint64_t n = std::strtoull(text.substr(0, end).c_str(), nullptr, 10);
  const auto bits = static_cast<unsigned>(unit.empty() ? 0 : 10 * (shift + 1));
  if (n > (kUnbounded >> bits)) throw makeError("{}: '{}' is more bytes than can be counted", what, text);
  return n << bits;
}

std::string formatBytes(std::uint64_t bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB"};
  double v = static_cast<double>(bytes);
  int u = 0;
  while (v >= 1024.0 && u < 4) {
    v /= 1024.0;
    ++u;
  }
  return u == 0 ? fmt::format("{} bytes", bytes) : fmt::format("{:.1f} {}", v, units[u]);
}

}  // namespace fxt
