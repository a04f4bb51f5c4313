// ProgressBar and RunControl: what a long ray-tracing run (a ground-truth frame, a bake) reports
// while it works and how a caller stops it. Jobs on any worker call ProgressBar::advance(); the
// bar redraws one terminal line on stderr when the whole percentage changes. Used by
// ground_truth.h and the tile runner (tiles.h); the tools and benches own the bars.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>

namespace halogen::bake {

class ProgressBar {
 public:
  // `enabled` false: counts but never prints (tests, non-interactive runs).
  ProgressBar(std::string label, uint64_t total, bool enabled = true, std::FILE* out = stderr);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // Thread-safe; called from jobs. Redraws at most once per whole percent.
  void advance(uint64_t units = 1);
  // Draws 100 % (or where it stopped) and ends the line; idempotent, also run by the destructor.
  void finish();
  uint64_t done() const { return done_.load(std::memory_order_relaxed); }
  uint64_t total() const { return total_; }

  // Whether stderr is a terminal: the tools' default for `enabled`.
  static bool stderr_is_terminal();

 private:
  void draw(uint64_t done);
  std::string label_;
  uint64_t total_;
  bool enabled_;
  std::FILE* out_;
  std::atomic<uint64_t> done_{0};
  std::atomic<int> drawn_percent_{-1};
  std::mutex draw_mutex_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
};

// How a caller watches and stops a run. Both pointers are optional and must outlive the run.
// Cancelling lets the tiles already started finish and skips the rest; the run then reports
// itself incomplete and nothing is written from it.
struct RunControl {
  const std::atomic<bool>* cancel = nullptr;
  ProgressBar* progress = nullptr;
  bool cancelled() const { return cancel != nullptr && cancel->load(std::memory_order_relaxed); }
};

}  // namespace halogen::bake
