// See error_post.h. The scene: a grey floor with boxes from 1.8 m (in front of the depth of
// field's band) through the band at 4 m to 24 m, a box sliding sideways at 5.5 m, under a sun
// without shadows and an ambient term, every surface below 1 (so the clamped display image is
// the HDR light, and averaging display images in linear light is averaging the HDR light).
// Frame time runs in frames: t = 0 is the frame drawn, t = -1 the one before; the camera turns
// kYawPerFrame and the box slides kBoxPerFrame per frame.
//   Motion blur reference: the shutter (MotionBlur::shutter of a frame, centred on t = 0, the
//   span the blur reaches: half the motion each way) sampled at `subframes` evenly spaced
//   times, each sub-frame drawn sharp (camera and box placed at that time, no motion), the
//   images averaged in linear light. Rows: blur off (the sharp frame), the taps per pixel
//   (RendererSettings::motion_blur_samples), the still-tile threshold; and the reference with
//   half its sub-frames against itself (how far from converged it is).
//   Depth of field reference: the sharp frame (t = 0, no motion) scattered on the CPU at full
//   size by the model's own circle of confusion (encoding::dof_coc of each pixel's view depth,
//   from the depth buffer): every pixel spreads its light evenly over the integer pixels within
//   its circle (radius at least half a pixel: in focus, itself only); each pixel takes the
//   circles covering it nearest first, each adding its share until the coverage reaches 1, and
//   is divided by the coverage taken. Near circles cover what is behind them; an in-focus pixel
//   hides everything behind it. Rows: depth of field off, the taps (RendererSettings::dof_taps),
//   the near field off (RendererSettings::dof_near_field).
#include "error_post.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "halogen/render/deferred_renderer.h"
#include "halogen/render/host_image.h"
#include "halogen/render/image_error.h"
#include "halogen/render/procedural.h"
#include "halogen/render/shared/gbuffer_encoding.h"
#include "halogen/render/shared/post_encoding.h"

namespace halogen::bench {
namespace {

using render::FrameDescription;
using render::HostImage;

const float kYawPerFrame = glm::radians(2.5f);
constexpr float kBoxPerFrame = 0.12f;  // metres, along x

render::SceneAsset post_scene() {
  render::SceneAsset a;
  auto material = [&](glm::vec3 c) {
    render::MaterialAsset m;
    m.base_color = glm::vec4(c, 1.0f);
    m.metallic = 0.0f;
    m.roughness = 0.8f;
    return render::add_material(a, m);
  };
  const uint32_t grey = material(glm::vec3(0.55f)), red = material({0.7f, 0.25f, 0.2f}), blue = material({0.2f, 0.35f, 0.7f}),
                 white = material(glm::vec3(0.8f));
  render::add_plane(a, 80.0f, glm::mat4(1.0f), grey);
  auto box = [&](glm::vec3 at, glm::vec3 half, uint32_t m) {
    render::add_box(a, half, glm::translate(glm::mat4(1.0f), at), m);
  };
  box({-0.35f, 0.9f, -0.3f}, {0.12f, 0.12f, 0.12f}, white);  // 1.8 m from the eye: the near field
  box({0.9f, 0.5f, -2.5f}, {0.3f, 0.5f, 0.3f}, red);        // in the band
  box({-1.2f, 0.5f, -2.7f}, {0.2f, 0.5f, 0.2f}, blue);
  box({2.5f, 1.0f, -7.5f}, {0.5f, 1.0f, 0.5f}, red);
  box({-3.5f, 1.5f, -12.0f}, {0.6f, 1.5f, 0.6f}, blue);
  box({1.0f, 2.0f, -22.0f}, {2.0f, 2.0f, 0.5f}, white);
  // Small cubes over the floor, 0.7 m apart out to 20 m: edges at every depth for the blurs.
  for (int row = 0; row < 28; ++row)
    for (int col = -6; col <= 6; ++col)
      box({0.7f * float(col) + 0.35f * float(row % 2), 0.08f, 0.5f - 0.7f * float(row)}, glm::vec3(0.08f),
          (row + col) % 3 == 0 ? red : (row + col) % 3 == 1 ? blue : white);
  box({0.0f, 0.0f, 0.0f}, {0.3f, 0.3f, 0.3f}, white);  // the sliding box: the last draw (frame_at)
  return a;
}

glm::mat4 camera_at(float t) {
  return glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 1.1f, 1.5f)) *
         glm::rotate(glm::mat4(1.0f), kYawPerFrame * t, glm::vec3(0.0f, 1.0f, 0.0f)) *
         glm::rotate(glm::mat4(1.0f), -0.08f, glm::vec3(1.0f, 0.0f, 0.0f));
}
glm::vec3 box_at(float t) { return {-0.8f + kBoxPerFrame * t, 0.35f, -4.0f}; }

// The frame at time t, its motion vectors from time `prev` (prev == t: nothing moves).
FrameDescription frame_at(const render::SceneAsset& asset, const render::GpuScene& gpu, float aspect, float t, float prev) {
  FrameDescription f;
  f.view = render::make_view(camera_at(t), 0.9f, aspect, 0.1f, 100.0f);
  f.view.prev_view_proj = f.view.proj * glm::inverse(camera_at(prev));
  render::DirectionalLight sun;
  sun.direction = glm::normalize(glm::vec3(-0.4f, -0.8f, -0.45f));
  sun.intensity = 1.1f;
  f.suns.push_back(sun);
  f.ambient = glm::vec3(0.2f);
  f.background = glm::vec3(0.35f, 0.45f, 0.6f);
  gpu.append_draws(asset, glm::mat4(1.0f), f.opaque);
  render::DrawPart& moving = f.opaque.back();
  moving.world = glm::translate(glm::mat4(1.0f), box_at(t));
  moving.prev_world = glm::translate(glm::mat4(1.0f), box_at(prev));
  return f;
}

std::vector<float> to_linear(const HostImage& im) {
  std::vector<float> out(std::size_t(im.width) * im.height * 3);
  for (std::size_t i = 0; i < out.size() / 3; ++i)
    for (int c = 0; c < 3; ++c)
      out[i * 3 + c] = encoding::srgb_decode(float(std::to_integer<uint8_t>(im.pixels[i * 4 + c])) / 255.0f);
  return out;
}

HostImage to_image(const std::vector<float>& linear, uint32_t w, uint32_t h) {
  HostImage im;
  im.width = w;
  im.height = h;
  im.pixels.resize(std::size_t(w) * h * 4);
  for (std::size_t i = 0; i < std::size_t(w) * h; ++i) {
    for (int c = 0; c < 3; ++c)
      im.pixels[i * 4 + c] = std::byte(uint8_t(std::lround(encoding::srgb_encode(linear[i * 3 + c]) * 255.0f)));
    im.pixels[i * 4 + 3] = std::byte(255);
  }
  return im;
}

// The depth of field reference (see the top of this file).
HostImage dof_reference(const HostImage& sharp, const std::vector<float>& depth, const render::View& view,
                        const render::DepthOfField& d) {
  const uint32_t w = sharp.width, h = sharp.height;
  const std::vector<float> colour = to_linear(sharp);
  const glm::mat4 inv_proj = glm::inverse(view.proj);
  std::vector<float> z(std::size_t(w) * h), radius(z.size()), share(z.size());
  for (std::size_t i = 0; i < z.size(); ++i) {
    if (depth[i] >= 1.0f) {
      z[i] = view.zfar;  // the background, as the shaders take it
    } else {
      const glm::vec4 v = inv_proj * glm::vec4(0.0f, 0.0f, encoding::world_depth_from_stored(depth[i]), 1.0f);
      z[i] = -v.z / v.w;
    }
    radius[i] = std::max(std::abs(encoding::dof_coc(z[i], d.focus_distance, d.focus_range, d.transition, d.max_radius_px)), 0.5f);
    // The integer pixels within the circle: its light is spread evenly over them.
    const int reach = int(std::floor(radius[i]));
    int count = 0;
    for (int dy = -reach; dy <= reach; ++dy)
      count += 2 * int(std::floor(std::sqrt(std::max(radius[i] * radius[i] - float(dy * dy), 0.0f)))) + 1;
    share[i] = 1.0f / float(count);
  }
  const int reach = int(std::ceil(d.max_radius_px));
  std::vector<float> out(colour.size());
  struct Cover {
    float z, share;
    std::size_t at;
  };
  std::vector<Cover> covers;
  for (int py = 0; py < int(h); ++py)
    for (int px = 0; px < int(w); ++px) {
      covers.clear();
      for (int qy = std::max(0, py - reach); qy <= std::min(int(h) - 1, py + reach); ++qy)
        for (int qx = std::max(0, px - reach); qx <= std::min(int(w) - 1, px + reach); ++qx) {
          const std::size_t q = std::size_t(qy) * w + qx;
          const float dx = float(qx - px), dy = float(qy - py);
          if (dx * dx + dy * dy <= radius[q] * radius[q]) covers.push_back({z[q], share[q], q});
        }
      std::sort(covers.begin(), covers.end(), [](const Cover& a, const Cover& b) { return a.z < b.z || (a.z == b.z && a.at < b.at); });
      glm::vec3 sum(0.0f);
      float taken = 0.0f;
      for (const Cover& c : covers) {
        const float a = std::min(c.share, 1.0f - taken);
        sum += a * glm::vec3(colour[c.at * 3], colour[c.at * 3 + 1], colour[c.at * 3 + 2]);
        taken += a;
        if (taken >= 1.0f) break;
      }
      const std::size_t p = std::size_t(py) * w + px;
      for (int c = 0; c < 3; ++c) out[p * 3 + c] = sum[c] / std::max(taken, 1e-6f);
    }
  return to_image(out, w, h);
}

// One setting's timing: medians of the frame's GPU time and of the passes `effect` names.
struct Timing {
  double gpu = 0.0, effect = 0.0, post = 0.0;
};
Timing time_setting(render::DeferredRenderer& r, const FrameDescription& f, const render::GpuScene& scene, int frames,
                    const std::function<bool(const std::string&)>& effect) {
  r.render(f, scene);  // pipelines made
  std::vector<double> gpu, eff, post;
  for (int i = 0; i < frames; ++i) {
    const render::FrameStats s = r.render(f, scene);
    double g = 0.0, e = 0.0, p = 0.0;
    for (const render::PassStats& pass : s.passes) {
      if (!pass.recorded) continue;
      g += pass.gpu_ms;
      if (effect(pass.name)) e += pass.gpu_ms;
      if (pass.name == "post" || pass.name == "output") p += pass.gpu_ms;
    }
    gpu.push_back(g);
    eff.push_back(e);
    post.push_back(p);
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  return {median(gpu), median(eff), median(post)};
}

}  // namespace

void run_post_knobs(const render::Context& ctx, render::PipelineCache& cache, uint32_t w, uint32_t h,
                    const PostKnobOptions& opt, nlohmann::json& rows) {
  render::DeferredRenderer r(ctx, cache, {w, h});
  const render::SceneAsset asset = post_scene();
  const auto gpu = r.upload(asset);
  const float aspect = float(w) / float(h);
  auto emit = [&](const std::string& scene, const std::string& reference, const std::string& knob, const std::string& value,
                  const Timing& t, const HostImage& ref, const HostImage& image) {
    const render::FlipResult fr = render::flip(ref, image);
    const double p = render::psnr(ref, image);
    const int md = render::max_channel_difference(ref, image);
    std::printf("%-18s %4ux%-4u %-27s %-9s %8.2f %8.2f %8.2f %8.5f %7.4f %6.2f %4d\n", scene.c_str(), w, h, knob.c_str(),
                value.c_str(), t.gpu, t.effect, t.post, fr.mean, fr.p99, std::isinf(p) ? 999.0 : p, md);
    std::fflush(stdout);
    if (!opt.image_dir.empty() && (knob == "default" || value == "off")) {
      const std::string stem = opt.image_dir + "/" + scene + "_" + std::to_string(w) + "x" + std::to_string(h);
      render::write_image(image, stem + "_" + (knob == "default" ? "default" : knob + "_off") + ".png");
      render::write_image(ref, stem + "_reference.png");
    }
    rows.push_back({{"scene", scene}, {"reference", reference}, {"width", w}, {"height", h}, {"knob", knob}, {"value", value},
                    {"gpu_ms", t.gpu}, {"effect_ms", t.effect}, {"post_or_output_ms", t.post}, {"flip_mean", fr.mean},
                    {"flip_p99", fr.p99}, {"psnr", std::isinf(p) ? 999.0 : p}, {"max_diff", md}});
  };
  std::printf("%-18s %-9s %-27s %-9s %8s %8s %8s %8s %7s %6s %4s\n", "post scene", "size", "knob", "value", "gpu ms",
              "effect", "post/out", "FLIP", "p99", "PSNR", "max");

  if (opt.motion) {
    render::PostProcess blur;
    blur.motion_blur.enabled = true;
    const float shutter = blur.motion_blur.shutter;
    // The reference: `subframes` sharp frames across the shutter, averaged in linear light (and
    // the first of each pair alone: half as many, for how far from converged it is).
    // (Two declarations: GCC 12 warns falsely, -Wfree-nonheap-object, on the pair in one.)
    const std::size_t values = std::size_t(w) * h * 3;
    std::vector<double> sum(values, 0.0);
    std::vector<double> half(values, 0.0);
    for (int k = 0; k < opt.subframes; ++k) {
      const float t = shutter * ((float(k) + 0.5f) / float(opt.subframes) - 0.5f);
      r.render(frame_at(asset, *gpu, aspect, t, t), *gpu);
      const std::vector<float> lin = to_linear(r.read_output());
      for (std::size_t i = 0; i < sum.size(); ++i) {
        sum[i] += lin[i];
        if (k % 2 == 0) half[i] += lin[i];
      }
    }
    std::vector<float> avg(sum.size()), avg_half(sum.size());
    for (std::size_t i = 0; i < sum.size(); ++i) {
      avg[i] = float(sum[i] / opt.subframes);
      avg_half[i] = float(half[i] / ((opt.subframes + 1) / 2));
    }
    const HostImage reference = to_image(avg, w, h);
    const std::string ref_name = std::to_string(opt.subframes) + " sub-frames";
    auto motion = [](const std::string& n) { return n.rfind("motion_", 0) == 0; };
    emit("post_motion", ref_name, "reference_subframes", std::to_string((opt.subframes + 1) / 2), Timing{}, reference,
         to_image(avg_half, w, h));
    FrameDescription sharp = frame_at(asset, *gpu, aspect, 0.0f, -1.0f);
    const Timing off = time_setting(r, sharp, *gpu, opt.frames, motion);
    emit("post_motion", ref_name, "motion_blur", "off", off, reference, r.read_output());
    FrameDescription f = sharp;
    f.post = blur;
    for (uint32_t samples : {4u, 8u, 12u, 24u, 48u}) {
      r.settings().motion_blur_samples = samples;
      const Timing t = time_setting(r, f, *gpu, opt.frames, motion);
      emit("post_motion", ref_name, samples == 12u ? "default" : "motion_blur_samples", std::to_string(samples), t, reference,
           r.read_output());
    }
    r.settings() = render::RendererSettings{};
    for (float threshold : {2.0f, 8.0f}) {
      FrameDescription g = f;
      g.post.motion_blur.threshold_px = threshold;
      const Timing t = time_setting(r, g, *gpu, opt.frames, motion);
      emit("post_motion", ref_name, "motion_blur_threshold_px", std::to_string(threshold), t, reference, r.read_output());
    }
  }

  if (opt.dof) {
    FrameDescription sharp = frame_at(asset, *gpu, aspect, 0.0f, 0.0f);
    render::DepthOfField d;
    d.enabled = true;
    d.focus_distance = 4.0f;
    d.focus_range = 1.0f;
    d.transition = 3.0f;
    d.max_radius_px = 8.0f * float(h) / 720.0f;  // the same blur relative to the frame at every size
    d.max_radius_px = std::max(d.max_radius_px, 1.0f);
    auto dof = [](const std::string& n) { return n.rfind("dof_", 0) == 0; };
    const Timing off = time_setting(r, sharp, *gpu, opt.frames, dof);
    const HostImage sharp_image = r.read_output();
    const HostImage reference = dof_reference(sharp_image, r.read_depth(), sharp.view, d);
    const std::string ref_name = "CPU scatter by the model's CoC";
    emit("post_dof", ref_name, "dof", "off", off, reference, sharp_image);
    FrameDescription f = sharp;
    f.post.dof = d;
    for (uint32_t taps : {8u, 16u, 24u, 48u, 96u}) {
      r.settings().dof_taps = taps;
      const Timing t = time_setting(r, f, *gpu, opt.frames, dof);
      emit("post_dof", ref_name, taps == 24u ? "default" : "dof_taps", std::to_string(taps), t, reference, r.read_output());
    }
    r.settings() = render::RendererSettings{};
    r.settings().dof_near_field = false;
    const Timing t = time_setting(r, f, *gpu, opt.frames, dof);
    emit("post_dof", ref_name, "dof_near_field", "off", t, reference, r.read_output());
    r.settings() = render::RendererSettings{};
  }
}

}  // namespace halogen::bench
