// FixedTimestep: the simulation runs at a fixed rate (60 Hz) whatever the render rate. The
// caller measures real frame time (the only place the wall clock is read) or, in replays and
// headless runs, passes a fixed frame time; advance() says how many ticks to run now, and
// alpha() where the displayed frame lies between the last two ticks. Nothing inside the
// simulation sees the wall clock: a replay of the same inputs gives the same ticks.
#pragma once

#include <algorithm>
#include <cstdint>

namespace halogen::gameplay {

class FixedTimestep {
 public:
  static constexpr double kDefaultTickSeconds = 1.0 / 60.0;

  explicit FixedTimestep(double tick_seconds = kDefaultTickSeconds, uint32_t max_ticks_per_frame = 8)
      : tick_(tick_seconds), max_ticks_(max_ticks_per_frame) {}

  // Adds `frame_seconds` of real time; returns the ticks to simulate now (at most
  // max_ticks_per_frame: after a long stall the simulation slows down instead of spiralling).
  uint32_t advance(double frame_seconds) {
    // NaN and negative frame times add nothing (a NaN would stay in the accumulator for good).
    accumulator_ += frame_seconds > 0.0 ? std::min(frame_seconds, 1.0) : 0.0;
    auto ticks = static_cast<uint32_t>(accumulator_ / tick_);
    if (ticks > max_ticks_) {
      ticks = max_ticks_;
      accumulator_ = 0.0;
    } else {
      accumulator_ -= ticks * tick_;
    }
    return ticks;
  }

  // 0..1: the fraction of a tick elapsed since the last one (display interpolation).
  float alpha() const { return static_cast<float>(std::clamp(accumulator_ / tick_, 0.0, 1.0)); }
  double tick_seconds() const { return tick_; }

 private:
  double tick_;
  uint32_t max_ticks_;
  double accumulator_ = 0.0;
};

}  // namespace halogen::gameplay
