// See ground_truth.h. The shading below follows render/shaders/gbuffer.frag, sun.glsl,
// local_light.frag and sky.frag term by term; the arithmetic they share comes from the same
// encoding header, compiled here as C++.
#include "halogen/bake/ground_truth.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "direct_light.h"
#include "halogen/bake/error.h"
#include "halogen/bake/tiles.h"
#include "halogen/render/shared/gbuffer_encoding.h"

namespace halogen::bake {
namespace {

struct Shader {
  const TraceScene& scene;
  const render::FrameDescription& frame;
  const GroundTruthSettings& settings;
  detail::DirectLights lights;
  StaticLights statics;  // the frame's lights, for the indirect paths
  detail::PathTracer tracer;
  glm::mat4 inv_view{1.0f}, inv_proj{1.0f};

  Shader(const TraceScene& s, const render::FrameDescription& f, const GroundTruthSettings& g)
      : scene(s), frame(f), settings(g), lights(f.lights, f.suns, [&g](const auto& light) {
          return g.visibility == Visibility::every_light || (g.visibility == Visibility::casting_lights && light.cast_shadows);
        }),
        statics{f.lights, f.suns, f.sky, f.background}, tracer(s, statics) {
    inv_view = glm::inverse(frame.view.view);
    inv_proj = glm::inverse(frame.view.proj);
  }

  glm::vec3 sky(const glm::vec3& direction) const {
    return frame.sky.enabled ? detail::sky_radiance(frame.sky, glm::normalize(direction), &frame.suns) : frame.background;
  }

  // One camera ray through (px, py) in pixels: its light and irradiance; `rays` counts queries.
  // The indirect light reaching the hit around normal n (the lightmap texel's estimator).
  glm::vec3 indirect(const HitPoint& hp, const glm::vec3& n, uint32_t& rng, uint64_t& rays) const {
    const glm::vec3 origin = TraceScene::offset_origin(hp.position, hp.geometric_normal);
    glm::vec3 sum(0.0f);
    for (uint32_t i = 0; i < settings.indirect_samples; ++i) {
      const glm::vec3 d = detail::cosine_direction(n, next_uniform(rng), next_uniform(rng));
      sum += tracer.radiance(origin, d, settings.indirect_bounces, rng, rays);
    }
    return sum / float(settings.indirect_samples);
  }

  void shade(float px, float py, uint32_t seed, glm::vec3& light, glm::vec3& irradiance, uint64_t& rays) const {
    using namespace encoding;
    const glm::vec2 uv(px / float(settings.width), py / float(settings.height));
    const glm::vec3 near_view = view_position_from_depth(inv_proj, uv, 0.0f);
    const glm::vec3 far_view = view_position_from_depth(inv_proj, uv, 1.0f);
    const glm::vec3 near = glm::vec3(inv_view * glm::vec4(near_view, 1.0f));
    const glm::vec3 far = glm::vec3(inv_view * glm::vec4(far_view, 1.0f));
    Ray camera{near, far - near, 0.0f, 1.0f};
    rays += 1;
    const std::optional<TraceHit> hit = scene.intersect(camera, true);
    if (!hit) {
      light = sky(camera.direction);
      irradiance = glm::vec3(0.0f);
      return;
    }
    const HitPoint hp = scene.hit_point(*hit, camera.direction);
    const Surface s = evaluate_surface(scene.asset(), *hp.material, hp.inputs);
    const glm::vec3 v = hp.inputs.to_eye;
    glm::vec3 prebaked = frame.ambient;
    if (settings.indirect_samples > 0) {
      uint32_t rng = seed;
      // Around the shading normal on the side the camera sees (a back face's flipped one).
      glm::vec3 n = s.normal;
      if (glm::dot(n, hp.geometric_normal) < 0.0f) n = hp.geometric_normal;
      prebaked = indirect(hp, n, rng, rays);
    }
    light = prebaked * (s.albedo + glm::vec3(s.spec_intensity)) * s.occlusion + s.emissive;
    irradiance = prebaked * s.occlusion;
    const glm::vec3 origin = TraceScene::offset_origin(hp.position, hp.geometric_normal);
    const float sun_occlusion = settings.material_sun_occlusion ? s.sun_occlusion : 1.0f;
    lights.gather(scene, hp.position, origin, s.normal, sun_occlusion, rays, [&](const glm::vec3& l, const glm::vec3& e) {
      light += e * phong(s.albedo, s.spec_intensity, s.spec_power, s.normal, l, v);
      irradiance += e * std::max(glm::dot(s.normal, l), 0.0f);
    });
  }
};

}  // namespace

render::HostImage GroundTruth::light_image() const {
  render::HostImage img;
  img.width = width;
  img.height = height;
  img.type = render::PixelType::f32;
  img.pixels.resize(std::size_t(width) * height * 4 * sizeof(float));
  auto* out = reinterpret_cast<float*>(img.pixels.data());
  for (std::size_t i = 0; i < light.size(); ++i) {
    out[4 * i] = light[i].r;
    out[4 * i + 1] = light[i].g;
    out[4 * i + 2] = light[i].b;
    out[4 * i + 3] = 1.0f;
  }
  return img;
}

render::HostImage GroundTruth::display_image() const {
  render::HostImage img;
  img.width = width;
  img.height = height;
  img.pixels.resize(std::size_t(width) * height * 4);
  for (std::size_t i = 0; i < light.size(); ++i) {
    img.pixels[4 * i] = std::byte{linear_to_srgb8(light[i].r)};
    img.pixels[4 * i + 1] = std::byte{linear_to_srgb8(light[i].g)};
    img.pixels[4 * i + 2] = std::byte{linear_to_srgb8(light[i].b)};
    img.pixels[4 * i + 3] = std::byte{255};
  }
  return img;
}

GroundTruth render_ground_truth(jobs::JobScheduler& jobs, const TraceScene& scene, const render::FrameDescription& frame,
                                const GroundTruthSettings& settings, const RunControl& control) {
  if (settings.width == 0 || settings.height == 0 || settings.width > 16384 || settings.height > 16384)
    throw Error("ground truth: size " + std::to_string(settings.width) + "x" + std::to_string(settings.height) +
                " is outside 1..16384");
  if (settings.samples_per_pixel == 0 || settings.samples_per_pixel > 4096)
    throw Error("ground truth: samples_per_pixel " + std::to_string(settings.samples_per_pixel) + " is outside 1..4096");
  const auto start = std::chrono::steady_clock::now();
  const Shader shader(scene, frame, settings);
  GroundTruth gt;
  gt.width = settings.width;
  gt.height = settings.height;
  gt.light.assign(std::size_t(gt.width) * gt.height, glm::vec3(0.0f));
  gt.irradiance.assign(gt.light.size(), glm::vec3(0.0f));
  std::atomic<uint64_t> rays{0};
  const uint32_t spp = settings.samples_per_pixel;
  gt.complete = run_tiles(
      jobs, gt.width, gt.height, settings.tile_size,
      [&](const Tile& tile) {
        uint64_t tile_rays = 0;
        for (uint32_t y = tile.y0; y < tile.y1; ++y)
          for (uint32_t x = tile.x0; x < tile.x1; ++x) {
            const uint64_t pixel = uint64_t(y) * gt.width + x;
            glm::vec3 light(0.0f), irradiance(0.0f);
            for (uint32_t s = 0; s < spp; ++s) {
              float jx = 0.5f, jy = 0.5f;
              if (spp > 1) {
                uint32_t state = sample_seed(pixel, s, 0);
                jx = next_uniform(state);
                jy = next_uniform(state);
              }
              glm::vec3 l, e;
              shader.shade(float(x) + jx, float(y) + jy, sample_seed(pixel, s, 5), l, e, tile_rays);
              light += l;
              irradiance += e;
            }
            gt.light[pixel] = light / float(spp);
            gt.irradiance[pixel] = irradiance / float(spp);
          }
        rays.fetch_add(tile_rays, std::memory_order_relaxed);
      },
      control);
  gt.rays = rays.load();
  gt.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return gt;
}

void write_ground_truth(const GroundTruth& gt, const std::string& stem) {
  if (!gt.complete) throw Error("ground truth for " + stem + " is incomplete (cancelled); nothing written");
  for (const auto& [image, ext] : {std::pair{gt.light_image(), std::string(".exr")}, std::pair{gt.display_image(), std::string(".png")}}) {
    const std::string path = stem + ext, partial = stem + ".partial" + ext;
    try {
      render::write_image(image, partial);
      std::filesystem::rename(partial, path);
    } catch (const std::exception& e) {
      std::error_code ignored;
      std::filesystem::remove(partial, ignored);
      throw Error("writing " + path + ": " + e.what());
    }
  }
}

}  // namespace halogen::bake
