#include "tools/progress/progress.hpp"

#include <cstdio>
#include <cstdlib>
#include <utility>

namespace mrio::cli {

std::string format_duration(double s) {
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  }
  return buf;
}

namespace {

// MRIO_PROGRESS_AFTER_S overrides the one second a command runs before its line appears (0: at once,
// so that a test sees the line of a short run).
double quiet_period_s() {
  const char* v = std::getenv("MRIO_PROGRESS_AFTER_S");
  if (!v) return 1.0;
  char* end = nullptr;
  const double s = std::strtod(v, &end);
  return end != v && s >= 0.0 ? s : 1.0;
}

}  // namespace

ProgressLine::ProgressLine(std::string label, bool enabled)
    : label_(std::move(label)),
      enabled_(enabled),
      after_s_(quiet_period_s()),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

ProgressLine::~ProgressLine() {
  if (printed_) std::fputc('\n', stderr);
}

void ProgressLine::update(std::size_t done, std::size_t total) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const bool last = done >= total;
  // Nothing within the quiet period (a short run stays silent); then at most one redraw per 500 ms, and
  // always the final count.
  if (elapsed < after_s_ || (!last && printed_ && now - last_ < std::chrono::milliseconds(500))) return;
  last_ = now;
  printed_ = true;
  const double eta = done > 0 ? elapsed / static_cast<double>(done) * static_cast<double>(total - done) : 0.0;
  std::fprintf(stderr, "\r%s %zu/%zu (%.0f%%) elapsed %s ETA %s ", label_.c_str(), done, total,
               total ? 100.0 * static_cast<double>(done) / static_cast<double>(total) : 100.0,
               format_duration(elapsed).c_str(), done > 0 ? format_duration(eta).c_str() : "?");
  std::fflush(stderr);
}

}  // namespace mrio::cli
