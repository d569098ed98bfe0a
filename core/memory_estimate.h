// Peak memory of the big jobs, estimated from the resolution before anything is allocated, and
// the budget they are held to: a job over budget is refused up front (fxt::Error, exit 2) with
// its estimate in the message, instead of dying of bad_alloc minutes into the work.
//
// The budget is the memory available now (MemAvailable in /proc/meminfo, or less when a cgroup
// limit leaves less), or FXTRUTH_MEMORY_BUDGET (bytes, or with a K/M/G/T suffix in powers of
// 1024: "8G") as the most the whole process may hold. Each check counts what the process
// already holds, so jobs that run while others' images are alive are judged on what is left.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/math.h"

namespace fxt {

struct MemoryEstimate {
  std::string job;  // "G-buffer at 1920x1080"
  std::vector<std::pair<std::string, std::uint64_t>> parts;  // what is alive at the peak, bytes

  [[nodiscard]] std::uint64_t bytes() const;
  // "2.1 GiB (G-buffer image, 14 float planes: 1.1 GiB; ...)".
  [[nodiscard]] std::string describe() const;
  // Adds `other`'s parts, for jobs whose results are alive at the same time.
  MemoryEstimate& add(const MemoryEstimate& other);
};

// Threads that may hold per-point sample state at once: the CPUs this process may run on.
[[nodiscard]] unsigned defaultWorkers();

// renderGBuffer: the image (14 float planes).
[[nodiscard]] MemoryEstimate gbufferMemory(ivec2 resolution);
// computeAoTruth: one image of 3 float planes per radius, each worker's directions and hit
// distances of its largest round (at most maxSamples x 32 bytes), and for the height-field
// reference the G-buffer it reads.
[[nodiscard]] MemoryEstimate aoTruthMemory(ivec2 resolution, std::size_t radii, int maxSamples, bool heightField,
                                           unsigned workers = defaultWorkers());
// computeMbTruth: the sharp frame (a G-buffer) and, when the shutter is integrated, the
// shutter average (8 float planes) and each worker's sample times and colors.
[[nodiscard]] MemoryEstimate mbTruthMemory(ivec2 resolution, int maxSamples, bool integrated,
                                           unsigned workers = defaultWorkers());
// One AO shader run from its inputs (depth, normals), their production formats, the GPU
// images (lavapipe's device memory is host memory), staging, readback and the result, which
// also bounds its comparison's working set: 39 floats per pixel.
[[nodiscard]] MemoryEstimate aoShaderRunMemory(ivec2 resolution);
// One motion-blur shader run, likewise: 40 floats per pixel.
[[nodiscard]] MemoryEstimate mbShaderRunMemory(ivec2 resolution);

struct MemoryBudget {
  std::uint64_t limit = 0;  // bytes the process may hold in all
  std::uint64_t held = 0;   // resident now
  std::string source;       // where the limit comes from, for messages
};

// Reads FXTRUTH_MEMORY_BUDGET (throws fxt::Error when it does not parse), else /proc/meminfo
// and the cgroup limit. Where none can be read, the limit is unbounded.
[[nodiscard]] MemoryBudget currentMemoryBudget();

// Throws fxt::Error (exit 2) naming the job, its estimate with its parts, and the budget when
// held + estimate exceeds the limit.
void requireMemory(const MemoryEstimate& estimate, const MemoryBudget& budget);
void requireMemory(const MemoryEstimate& estimate);  // against currentMemoryBudget()

// "512M", "8G", "123456" -> bytes; throws fxt::Error naming `what` otherwise.
[[nodiscard]] std::uint64_t parseByteSize(const std::string& text, const std::string& what);
// 1536 -> "1.5 KiB".
[[nodiscard]] std::string formatBytes(std::uint64_t bytes);

}  // namespace fxt
