// See dynamic_resolution.h.
#include "halogen/sandbox/dynamic_resolution.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace halogen::sandbox {
namespace {

constexpr float kStep = 1.0f / 32.0f;

void check(bool ok, const char* setting, const std::string& why) {
  if (!ok) throw std::invalid_argument(std::string("dynamic resolution: ") + setting + " " + why);
}

}  // namespace

DynamicResolution::DynamicResolution(const DynamicResolutionSettings& s) : settings_(s) {
  check(std::isfinite(s.target_ms) && s.target_ms >= 0.0, "target_ms", "must be a finite number >= 0");
  check(s.min_scale > 0.0f && s.min_scale <= 1.0f, "min_scale", "must be in (0, 1]");
  check(s.max_scale > 0.0f && s.max_scale <= 1.0f, "max_scale", "must be in (0, 1]");
  check(s.min_scale <= s.max_scale, "min_scale", "must not be above max_scale");
  check(s.window_frames > 0, "window_frames", "must be at least 1");
  check(s.band >= 0.0 && s.band < 1.0, "band", "must be in [0, 1)");
  check(s.max_step >= kStep, "max_step", "must be at least 1/32");
  scale_ = s.target_ms > 0.0 ? s.max_scale : 1.0f;
  times_.reserve(s.window_frames);
}

uint32_t DynamicResolution::scaled(uint32_t size) const {
  return std::max(16u, static_cast<uint32_t>(std::lround(double(size) * scale_)));
}

bool DynamicResolution::update(double frame_ms) {
  if (settings_.target_ms <= 0.0 || !std::isfinite(frame_ms) || frame_ms < 0.0) return false;
  if (settle_ > 0) {
    --settle_;
    return false;
  }
  times_.push_back(frame_ms);
  if (times_.size() < settings_.window_frames) return false;
  std::nth_element(times_.begin(), times_.begin() + std::ptrdiff_t(times_.size() / 2), times_.end());
  const double median = times_[times_.size() / 2];
  times_.clear();
  const double target = settings_.target_ms;
  if (median <= target * (1.0 + settings_.band) && median >= target * (1.0 - settings_.band)) return false;
  const double wanted = double(scale_) * std::sqrt(target / std::max(median, 1e-3));
  const float limited = std::clamp(float(wanted), scale_ - settings_.max_step, scale_ + settings_.max_step);
  // Whole 1/32 steps, rounded towards the current scale (a change is never a jitter of less).
  float next = scale_ + std::trunc((limited - scale_) / kStep) * kStep;
  next = std::clamp(next, settings_.min_scale, settings_.max_scale);
  if (std::abs(next - scale_) < 0.5f * kStep) return false;
  scale_ = next;
  settle_ = settings_.settle_frames;
  ++changes_;
  return true;
}

}  // namespace halogen::sandbox
