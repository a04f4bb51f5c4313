// See progress.h.
#include "halogen/bake/progress.h"

#include <unistd.h>

#include <algorithm>

namespace halogen::bake {

ProgressBar::ProgressBar(std::string label, uint64_t total, bool enabled, std::FILE* out)
    : label_(std::move(label)), total_(std::max<uint64_t>(total, 1)), enabled_(enabled), out_(out),
      start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() { finish(); }

bool ProgressBar::stderr_is_terminal() { return isatty(STDERR_FILENO) != 0; }

void ProgressBar::advance(uint64_t units) {
  const uint64_t done = done_.fetch_add(units, std::memory_order_relaxed) + units;
  if (!enabled_) return;
  const int percent = static_cast<int>(std::min<uint64_t>(done, total_) * 100 / total_);
  int drawn = drawn_percent_.load(std::memory_order_relaxed);
  // Only the job that moves the percentage draws; the others never wait for the terminal.
  if (percent <= drawn || !drawn_percent_.compare_exchange_strong(drawn, percent)) return;
  std::unique_lock lock(draw_mutex_, std::try_to_lock);
  if (lock.owns_lock() && !finished_) draw(done);
}

void ProgressBar::draw(uint64_t done) {
  constexpr int kWidth = 40;
  const double fraction = double(std::min(done, total_)) / double(total_);
  const int filled = static_cast<int>(fraction * kWidth);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string bar(std::size_t(filled), '#');
  bar.resize(kWidth, '.');
  std::fprintf(out_, "\r%s [%s] %3d%% %6.1f s", label_.c_str(), bar.c_str(), int(fraction * 100.0), seconds);
  std::fflush(out_);
}

void ProgressBar::finish() {
  std::lock_guard lock(draw_mutex_);
  if (finished_) return;
  finished_ = true;
  if (!enabled_) return;
  draw(done_.load(std::memory_order_relaxed));
  std::fputc('\n', out_);
  std::fflush(out_);
}

}  // namespace halogen::bake
