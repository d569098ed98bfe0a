// Wall-clock timing: a Stopwatch, and a ScopedTimer that adds its lifetime to a total.
#pragma once

#include <chrono>

namespace fxt {

class Stopwatch {
 public:
  Stopwatch() : start_(Clock::now()) {}
  void restart() { start_ = Clock::now(); }
  [[nodiscard]] double seconds() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
  }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_;
};

// Adds the seconds between construction and destruction to *total (e.g. a per-stage budget).
class ScopedTimer {
 public:
  explicit ScopedTimer(double* total) : total_(total) {}
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;
  ~ScopedTimer() { *total_ += watch_.seconds(); }

 private:
  double* total_;
  Stopwatch watch_;
};

}  // namespace fxt
