#include "core/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace fxt {

namespace {
std::atomic<bool> gQuiet{false};
}

void Progress::setQuiet(bool quiet) { gQuiet = quiet; }

std::string formatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  if (seconds < 60) return fmt::format("{:.1f}s", seconds);
  auto s = static_cast<long>(std::lround(seconds));
  if (s < 3600) return fmt::format("{}m{:02}s", s / 60, s % 60);
  return fmt::format("{}h{:02}m", s / 3600, (s % 3600) / 60);
}

Progress::Progress(std::string label, std::uint64_t total, Style style, double lineInterval)
    : label_(std::move(label)),
      total_(std::max<std::uint64_t>(total, 1)),
      style_(style),
      lineInterval_(lineInterval) {
  if (style_ == Style::Auto) {
    style_ = gQuiet ? Style::Silent : (::isatty(::fileno(stderr)) ? Style::Bar : Style::Lines);
  }
}

Progress::~Progress() { finish(); }

void Progress::advance(std::uint64_t units) {
  std::uint64_t done = done_.fetch_add(units, std::memory_order_relaxed) + units;
  if (style_ == Style::Silent) return;
  // Only one thread prints; the others carry on rather than wait.
  std::unique_lock lock(printMutex_, std::try_to_lock);
  if (lock.owns_lock()) report(done, false);
}

void Progress::finish() {
  std::lock_guard lock(printMutex_);
  if (finished_) return;
  finished_ = true;
  if (style_ != Style::Silent) report(done_.load(), true);
}

void Progress::report(std::uint64_t done, bool final) {
  const double elapsed = watch_.seconds();
  const double fraction = std::min(1.0, static_cast<double>(done) / static_cast<double>(total_));
  if (style_ == Style::Bar) {
    if (!final && elapsed - lastPrint_ < 0.1) return;
    lastPrint_ = elapsed;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : NAN;
    std::fprintf(stderr, "\r%s [%s%s] %5.1f%% %s %s", label_.c_str(),
                 std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(kWidth - filled), '.').c_str(),
                 100.0 * fraction, final ? "in" : "ETA",
                 formatDuration(final ? elapsed : eta).c_str());
    if (final) std::fputc('\n', stderr);
    std::fflush(stderr);
    return;
  }
  // Lines: one per 10%, and the final one with the time taken.
  const int decile = static_cast<int>(fraction * 10.0);
  if (!final && (decile == lastDecile_ || elapsed - lastPrint_ < lineInterval_)) return;
  lastDecile_ = decile;
  lastPrint_ = elapsed;
  if (final) {
    std::fprintf(stderr, "%s: done in %s\n", label_.c_str(), formatDuration(elapsed).c_str());
  } else if (decile > 0) {
    const double eta = elapsed * (1.0 - fraction) / fraction;
    std::fprintf(stderr, "%s: %d%% (ETA %s)\n", label_.c_str(), decile * 10,
                 formatDuration(eta).c_str());
  }
  std::fflush(stderr);
}

}  // namespace fxt
