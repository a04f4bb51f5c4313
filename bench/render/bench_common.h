// What the render benchmarks (error_bench, light_scaling_bench) share: the size option and the
// timing of frames.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "halogen/render/deferred_renderer.h"

namespace halogen::bench {

// "1280x720,640x360" -> the sizes, each side in [16, 8192]; `require_16_9`: every size must be
// 16:9 (the scenes' frames are). Throws std::runtime_error naming a bad item.
inline std::vector<std::pair<uint32_t, uint32_t>> parse_sizes(const std::string& text, bool require_16_9) {
  std::vector<std::pair<uint32_t, uint32_t>> sizes;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    uint32_t w = 0, h = 0;
    if (std::sscanf(item.c_str(), "%ux%u", &w, &h) != 2 || w < 16 || h < 16 || w > 8192 || h > 8192)
      throw std::runtime_error("bad size '" + item + "'");
    if (require_16_9 && w * 9 != h * 16) throw std::runtime_error("size '" + item + "' is not 16:9, the scenes' frames are");
    sizes.emplace_back(w, h);
  }
  if (sizes.empty()) throw std::runtime_error("no size given");
  return sizes;
}

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// A frame's GPU time: the sum of its recorded passes' timestamps.
inline double gpu_ms(const render::FrameStats& s) {
  double t = 0.0;
  for (const render::PassStats& p : s.passes) t += p.recorded ? p.gpu_ms : 0.0;
  return t;
}

// One pass's GPU time (0 when it did not run).
inline double pass_ms(const render::FrameStats& s, const char* name) {
  const render::PassStats* p = s.pass(name);
  return p && p->recorded ? p->gpu_ms : 0.0;
}

// The medians of `frames` renders of `f` after one warm-up (which also makes the pipelines a
// setting needs), and the last frame's statistics.
struct Timed {
  double gpu = 0.0, wall = 0.0;
  render::FrameStats last;
};
inline Timed time_frames(render::DeferredRenderer& r, const render::FrameDescription& f, const render::GpuScene& scene,
                         int frames) {
  r.render(f, scene);
  std::vector<double> g, w;
  Timed t;
  for (int i = 0; i < frames; ++i) {
    t.last = r.render(f, scene);
    g.push_back(gpu_ms(t.last));
    w.push_back(t.last.frame_ms);
  }
  t.gpu = median(g);
  t.wall = median(w);
  return t;
}

}  // namespace halogen::bench
