// What the post-processing device tests share (post_test.cpp, post_motion_test.cpp): the scene,
// a renderer around it, and the CPU's version of what the post pass writes.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include <glm/gtc/matrix_transform.hpp>

#include "halogen/render/deferred_renderer.h"
#include "halogen/render/draw_tree.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/render/shared/gbuffer_encoding.h"
#include "halogen/render/shared/post_encoding.h"

namespace halogen::render::post_testing {

// A floor, three grey boxes 3, 9 and 27 m away, a box glowing at RT0's top (emissive near 2) and a
// warm point light: dark, mid and saturated pixels over a long depth range.
struct PostScene {
  SceneAsset asset;
  FrameDescription frame;
  PostScene(uint32_t w, uint32_t h) {
    MaterialAsset grey;
    grey.base_color = glm::vec4(0.6f, 0.6f, 0.6f, 1.0f);
    grey.metallic = 0.0f;
    grey.roughness = 0.6f;
    const uint32_t g = add_material(asset, grey);
    MaterialAsset glow = grey;
    glow.base_color = glm::vec4(0.1f, 0.1f, 0.1f, 1.0f);
    glow.emissive = glm::vec3(1.9f, 1.6f, 1.1f);
    const uint32_t e = add_material(asset, glow);
    add_plane(asset, 80.0f, glm::mat4(1.0f), g);
    for (glm::vec3 at : {glm::vec3(-1.1f, 1.0f, -3.0f), glm::vec3(1.9f, 1.0f, -9.0f), glm::vec3(-5.0f, 1.0f, -27.0f)})
      add_box(asset, glm::vec3(0.5f, 1.0f, 0.5f), glm::translate(glm::mat4(1.0f), at), g);
    add_box(asset, glm::vec3(0.3f), glm::translate(glm::mat4(1.0f), glm::vec3(0.4f, 0.8f, -6.0f)), e);
    frame.view = make_view(glm::inverse(glm::lookAt(glm::vec3(0.0f, 1.6f, 2.0f), glm::vec3(0.0f, 0.8f, -10.0f),
                                                    glm::vec3(0.0f, 1.0f, 0.0f))),
                           0.9f, float(w) / float(h), 0.1f, 100.0f);
    append_asset_draws(asset, glm::mat4(1.0f), frame.opaque);
    frame.ambient = glm::vec3(0.25f);
    frame.background = glm::vec3(0.05f, 0.07f, 0.1f);
    LocalLight light;
    light.position = glm::vec3(-1.0f, 2.5f, -4.0f);
    light.radius = 9.0f;
    light.color = glm::vec3(1.0f, 0.8f, 0.6f);
    light.intensity = 2.5f;
    frame.lights.push_back(light);
  }
};

struct Rig {
  PipelineCache cache;
  DeferredRenderer renderer;
  PostScene scene;
  std::unique_ptr<GpuScene> gpu;
  Rig(const Context& ctx, uint32_t w, uint32_t h, uint32_t in_flight = 2,
      GBufferPrecision precision = GBufferPrecision::talk)
      : cache(ctx, ""), renderer(ctx, cache, make_desc(w, h, in_flight, precision)), scene(w, h) {
    gpu = renderer.upload(scene.asset);
  }
  static RendererDesc make_desc(uint32_t w, uint32_t h, uint32_t in_flight, GBufferPrecision precision) {
    RendererDesc d;
    d.width = w;
    d.height = h;
    d.frames_in_flight = in_flight;
    d.precision = precision;
    return d;
  }
  // Renders with `post`, returning the output (and RT0 in `rt0` when asked).
  HostImage render(const PostProcess& post, FrameStats* stats = nullptr, HostImage* rt0 = nullptr) {
    FrameDescription f = scene.frame;
    f.post = post;
    if (f.post.color.enabled) bake_color_luts(f.post.color);
    Capture c;
    c.output = true;
    c.gbuffer[0] = rt0 != nullptr;
    FrameResult r = renderer.finish(renderer.submit(f, *gpu, c));
    if (stats) *stats = r.stats;
    if (rt0) *rt0 = std::move(r.gbuffer[0]);
    return std::move(r.output);
  }
};

inline int channel(const HostImage& image, std::size_t pixel, int c) { return std::to_integer<int>(image.pixels[4 * pixel + c]); }

// The display value the post pass should write for a talk-mode RT0 texel (tone and grade only).
inline glm::vec3 expected_display(const HostImage& rt0, std::size_t p, const PostProcess& post) {
  glm::vec3 stored;
  for (int c = 0; c < 3; ++c) stored[c] = encoding::srgb_decode(float(channel(rt0, p, c)) / 255.0f);
  const glm::vec3 hdr = encoding::decode_accumulation(glm::vec4(stored, 0.0f)) * post.exposure;
  glm::vec3 e = encoding::srgb_encode3(encoding::tone_map(hdr, uint32_t(post.tone), post.white));
  if (post.color.enabled) e = apply_color_grade(post.color.near_grade, e);
  return e * 255.0f;
}

struct Difference {
  int worst = 0;
  double mean = 0.0;
};
inline Difference compare_to_expected(const HostImage& out, const HostImage& rt0, const PostProcess& post) {
  Difference d;
  const std::size_t n = std::size_t(out.width) * out.height;
  for (std::size_t p = 0; p < n; ++p) {
    const glm::vec3 want = expected_display(rt0, p, post);
    for (int c = 0; c < 3; ++c) {
      const int diff = std::abs(channel(out, p, c) - int(std::lround(want[c])));
      d.worst = std::max(d.worst, diff);
      d.mean += diff;
    }
  }
  d.mean /= double(3 * n);
  return d;
}

}  // namespace halogen::render::post_testing
