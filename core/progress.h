// Progress of long work: a bar with ETA when stderr is a terminal, plain lines otherwise (at
// each 10%, at most one per `lineInterval` seconds, so CI logs stay short). advance() is thread-safe and cheap.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

#include "core/timer.h"

namespace fxt {

class Progress {
 public:
  enum class Style { Auto, Bar, Lines, Silent };

  Progress(std::string label, std::uint64_t total, Style style = Style::Auto,
           double lineInterval = 5.0);
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress();  // finishes the line if finish() was not called

  void advance(std::uint64_t units = 1);
  void finish();
  [[nodiscard]] std::uint64_t done() const { return done_.load(); }

  // Global quiet switch (tests, --quiet): every Style::Auto reporter becomes Silent.
  static void setQuiet(bool quiet);

 private:
  void report(std::uint64_t done, bool final);

  std::string label_;
  std::uint64_t total_;
  Style style_;
  std::atomic<std::uint64_t> done_{0};
  std::mutex printMutex_;
  Stopwatch watch_;
  double lineInterval_;
  double lastPrint_ = 0.0;
  int lastDecile_ = -1;
  bool finished_ = false;
};

// "1h02m", "3m05s", "12.3s": short durations for ETAs and logs.
std::string formatDuration(double seconds);

}  // namespace fxt
