#pragma once
/// A status line on stderr for commands that take more than a moment (mrio simulate, run, sweep): what is
/// done of how much, elapsed time and an estimate of what is left, redrawn in place at most twice a
/// second and only once the work has run for a second (short runs print nothing; MRIO_PROGRESS_AFTER_S
/// sets that delay).
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace mrio::cli {

/// "1m05s", or "2h03m" from an hour on.
std::string format_duration(double seconds);

class ProgressLine {
 public:
  /// `label` starts the line (e.g. "simulate t1_lab_circle: frames"); disabled prints nothing (--quiet).
  ProgressLine(std::string label, bool enabled);
  /// Ends the line if anything was printed.
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  /// `done` of `total` finished; safe to call from several threads.
  void update(std::size_t done, std::size_t total);
  /// The same, so that std::ref(line) serves as the library's progress callback.
  void operator()(std::size_t done, std::size_t total) { update(done, total); }

 private:
  std::string label_;
  bool enabled_;
  bool printed_ = false;
  double after_s_;
  std::chrono::steady_clock::time_point start_, last_;
  std::mutex mutex_;
};

}  // namespace mrio::cli
