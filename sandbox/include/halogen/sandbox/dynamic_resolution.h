// Dynamic resolution (window mode, issue 19): the render's size follows the frame time. The
// sandbox feeds each frame's time (the interval the player sees) and renders the next frame at
// scale() times the window's width and height; the renderer blits the smaller render onto the
// window (ExternalTarget::width). Headless runs and replay checks never use it, so their frames
// stay deterministic.
//
// The rule: over a window of `window_frames` frames at one scale, the median frame time m.
// Above target x (1 + band) or below target x (1 - band) the scale moves towards
// scale x sqrt(target / m) (the pixels, scale squared, taken as what the time is proportional
// to), by at most `max_step` at once and in steps of 1/32, within [min_scale, max_scale]; inside
// the band nothing changes (the hysteresis that keeps it from hunting). After a change the
// first `settle_frames` frames are not counted (the resize itself, the new size's first frames).
#pragma once

#include <cstdint>
#include <vector>

namespace halogen::sandbox {

struct DynamicResolutionSettings {
  double target_ms = 33.0;  // 0: off (scale 1)
  float min_scale = 0.25f;
  float max_scale = 1.0f;
  uint32_t window_frames = 12;
  uint32_t settle_frames = 2;
  double band = 0.15;
  float max_step = 0.25f;
};

class DynamicResolution {
 public:
  // Throws std::invalid_argument naming the setting for values out of range (a target below 0
  // or not finite, scales outside (0, 1] or min above max, a zero window, a band outside [0, 1)).
  explicit DynamicResolution(const DynamicResolutionSettings& settings = {});

  // One finished frame's time in milliseconds (a non-finite or negative time is ignored).
  // Returns true when the scale changed.
  bool update(double frame_ms);
  float scale() const { return scale_; }
  uint32_t changes() const { return changes_; }
  // The render's size along one axis for a window `size` pixels long: scale() times it, at least 16.
  uint32_t scaled(uint32_t size) const;
  const DynamicResolutionSettings& settings() const { return settings_; }

 private:
  DynamicResolutionSettings settings_;
  float scale_ = 1.0f;
  uint32_t settle_ = 0;
  uint32_t changes_ = 0;
  std::vector<double> times_;
};

}  // namespace halogen::sandbox
