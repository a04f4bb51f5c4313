// Stability, far from the origin (docs/STABILITY.md "Far from the origin"). One small level (a
// floor, two crates and a pillar, a point light, a shadowed spot, a sun with four cascades)
// placed at 0 .. 1e6 m from the world origin, through the ECS and the extraction jobs as the
// sandbox renders it, with the camera placed the same way relative to it:
//   - camera-relative (the default): the image and the view-space position rebuilt from the
//     depth buffer match the level at the origin, at every distance;
//   - the world's own origin (ExtractionSettings::camera_relative = false, the baseline): they
//     drift away with the distance, the measured "before" curve;
//   - the cascades under sub-texel camera motion at 1e5 m: the texel snapping holds (each
//     cascade moves by whole texels, its map's content stays put between moves); snapping in
//     the frame's space instead (ignoring its origin) shimmers on every frame.
// HALOGEN_STABILITY_JSON=path writes the curve (tests/stability/plot_far_from_origin.py draws it);
// HALOGEN_STABILITY_IMAGES=folder writes the frames.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/ecs/registry.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/extraction.h"
#include "halogen/gameplay/transform_system.h"
#include "halogen/render/cascades.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/draw_tree.h"
#include "halogen/render/image_error.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/render/shared/gbuffer_encoding.h"
#include "halogen/spu_jobs/scheduler.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::gameplay {
namespace {

using testing::VulkanTest;

constexpr uint32_t kW = 320, kH = 180;

// Away from the origin along a direction that is on no axis (x and z both large).
glm::dvec3 placement(double distance) { return distance * glm::dvec3(0.8, 0.0, -0.6); }

struct Level {
  render::SceneAsset asset;
  std::vector<render::DrawTree> trees;
  Level() {
    render::MaterialAsset grey;
    grey.base_color = glm::vec4(0.65f, 0.63f, 0.6f, 1.0f);
    grey.roughness = 0.5f;
    grey.metallic = 0.0f;
    render::MaterialAsset wood = grey;
    wood.base_color = glm::vec4(0.6f, 0.35f, 0.2f, 1.0f);
    wood.roughness = 0.3f;
    const uint32_t floor = render::add_plane(asset, 60.0f, glm::mat4(1.0f), render::add_material(asset, grey));
    const uint32_t crate = render::add_box(asset, glm::vec3(0.5f), glm::mat4(1.0f), render::add_material(asset, wood));
    const uint32_t pillar = render::add_box(asset, glm::vec3(0.2f, 2.0f, 0.2f), glm::mat4(1.0f), 0);
    asset.instances.clear();  // the ECS places them
    for (uint32_t mesh : {floor, crate, pillar}) trees.push_back(render::single_mesh_tree(asset, mesh));
  }

  // The level's entities at `at`: every position composed in double.
  void spawn(ecs::Registry& r, glm::dvec3 at, bool sun_shadows) const {
    auto mesh = [&](uint32_t tree, glm::dvec3 p, float yaw) {
      const ecs::Entity e = r.create();
      Transform t;
      t.position = at + p;
      t.rotation = glm::angleAxis(yaw, glm::vec3(0, 1, 0));
      r.emplace<Transform>(e, t);
      r.emplace<WorldTransform>(e);
      r.emplace<MeshRenderer>(e, MeshRenderer{tree});
    };
    mesh(0, {0, 0, 0}, 0.0f);
    mesh(1, {0, 0.5, 0}, 0.3f);
    mesh(1, {-1.6, 0.5, -1.2}, -0.5f);
    mesh(2, {1.4, 2.0, -1.5}, 0.0f);
    auto light = [&](glm::dvec3 p, render::LocalLight l, glm::quat rotation) {
      const ecs::Entity e = r.create();
      Transform t;
      t.position = at + p;
      t.rotation = rotation;
      r.emplace<Transform>(e, t);
      r.emplace<WorldTransform>(e);
      r.emplace<LightComponent>(e, LightComponent{l, true});
    };
    render::LocalLight point;
    point.radius = 5.0f;
    point.intensity = 1.6f;
    point.color = glm::vec3(1.0f, 0.8f, 0.6f);
    light({-1.0, 1.6, 1.2}, point, glm::quat(1, 0, 0, 0));
    render::LocalLight spot;
    spot.type = render::LocalLightType::spot;
    spot.radius = 9.0f;
    spot.intensity = 2.0f;
    spot.cast_shadows = true;
    spot.min_marked_angular_size = 0.0f;
    // Shining down at the crates from above and behind the pillar.
    const glm::mat4 aim = glm::inverse(glm::lookAt(glm::vec3(2.5f, 4.0f, -3.0f), glm::vec3(0.0f), glm::vec3(0, 1, 0)));
    light({2.5, 4.0, -3.0}, spot, glm::quat_cast(glm::mat3(aim)));
    SunComponent sun;
    sun.sun.direction = glm::normalize(glm::vec3(-0.45f, -0.75f, -0.5f));
    sun.sun.intensity = 1.2f;
    sun.sun.cast_shadows = sun_shadows;
    sun.sun.cascades.shadow_distance = 30.0f;
    r.emplace<SunComponent>(r.create(), sun);
    update_world_transforms(r);
  }
};

CameraView camera_at(glm::dvec3 at, glm::dvec3 nudge = glm::dvec3(0.0)) {
  CameraView c;
  const glm::dvec3 eye = at + glm::dvec3(3.2, 2.2, 4.5) + nudge;
  c.world = glm::inverse(glm::lookAt(eye, at + glm::dvec3(0.0, 0.6, -0.4) + nudge, glm::dvec3(0, 1, 0)));
  c.aspect = float(kW) / float(kH);
  c.znear = 0.05f;
  c.zfar = 200.0f;
  return c;
}

struct Rendered {
  render::HostImage image;
  std::vector<glm::vec3> view_positions;  // per pixel; NaN where no geometry
  render::FrameDescription frame;
};

struct Fixture {
  render::PipelineCache cache;
  render::DeferredRenderer renderer;
  Level level;
  std::unique_ptr<render::GpuScene> scene;
  jobs::JobScheduler jobs{jobs::SchedulerConfig{.threads = 2}};
  explicit Fixture(const render::Context& ctx) : cache(ctx, ""), renderer(ctx, cache, {kW, kH}) {
    scene = renderer.upload(level.asset);
  }

  render::FrameDescription extract(const ecs::Registry& r, const CameraView& camera, bool camera_relative) {
    ExtractionSettings settings;
    settings.camera_relative = camera_relative;
    FrameExtractor extractor(settings);
    render::FrameDescription frame;
    ExtractionStats stats;
    const jobs::JobStatus status =
        jobs.run_main([&] { extractor.extract(jobs, r, level.trees, camera, frame, stats); });
    EXPECT_TRUE(status.ok()) << status.message;
    frame.ambient = glm::vec3(0.04f);
    return frame;
  }

  Rendered render(double distance, bool camera_relative, bool sun_shadows = true) {
    ecs::Registry r;
    level.spawn(r, placement(distance), sun_shadows);
    Rendered out;
    out.frame = extract(r, camera_at(placement(distance)), camera_relative);
    renderer.render(out.frame, *scene);
    out.image = renderer.read_output();
    const std::vector<float> depth = renderer.read_depth();
    const glm::mat4 inv_proj = glm::inverse(out.frame.view.proj);
    out.view_positions.resize(depth.size());
    for (uint32_t y = 0; y < kH; ++y)
      for (uint32_t x = 0; x < kW; ++x) {
        const float d = depth[y * kW + x];
        const glm::vec2 uv((float(x) + 0.5f) / float(kW), (float(y) + 0.5f) / float(kH));
        out.view_positions[y * kW + x] =
            d >= 1.0f ? glm::vec3(NAN)
                      : encoding::view_position_from_depth(inv_proj, uv, encoding::world_depth_from_stored(d));
      }
    return out;
  }
};

struct Error {
  double distance = 0.0;
  double flip_mean = 0.0, flip_p99 = 0.0, psnr = 0.0;
  double position_median = 0.0, position_p99 = 0.0;  // metres, over pixels with geometry in both
};

Error compare(double distance, const Rendered& home, const Rendered& away) {
  Error e;
  e.distance = distance;
  const render::FlipResult f = render::flip(home.image, away.image);
  e.flip_mean = f.mean;
  e.flip_p99 = f.p99;
  e.psnr = render::psnr(home.image, away.image);
  std::vector<double> d;
  for (std::size_t i = 0; i < home.view_positions.size(); ++i) {
    const glm::vec3 a = home.view_positions[i], b = away.view_positions[i];
    if (std::isnan(a.x) || std::isnan(b.x)) continue;
    d.push_back(glm::length(a - b));
  }
  std::sort(d.begin(), d.end());
  if (!d.empty()) {
    e.position_median = d[d.size() / 2];
    e.position_p99 = d[std::min(d.size() - 1, d.size() * 99 / 100)];
  }
  return e;
}

TEST_F(VulkanTest, FarFromTheOriginCameraRelativeKeepsTheErrorFlat) {
  Fixture fx(context());
  const Rendered home = fx.render(0.0, true);
  // The reference frame is lit, shadowed and has geometry almost everywhere.
  std::size_t covered = 0;
  for (const glm::vec3& p : home.view_positions) covered += std::isnan(p.x) ? 0 : 1;
  ASSERT_GT(covered, std::size_t(kW * kH) * 7 / 10);
  ASSERT_EQ(home.frame.sun_shadow.count, 4u);
  ASSERT_EQ(home.frame.shadow_lists.size(), 1u);

  const double distances[] = {0.0, 1e2, 1e3, 3e3, 1e4, 3e4, 1e5, 3e5, 1e6};
  std::vector<Error> relative, absolute;
  std::printf("far from the origin, against the level at the origin (%ux%u):\n", kW, kH);
  std::printf("  distance   | camera-relative: FLIP mean  p99     PSNR   position median  p99  | world origin: FLIP "
              "mean  p99     PSNR   position median  p99\n");
  for (double distance : distances) {
    const Rendered rel = fx.render(distance, true), abs = fx.render(distance, false);
    relative.push_back(compare(distance, home, rel));
    absolute.push_back(compare(distance, home, abs));
    const Error &r = relative.back(), &a = absolute.back();
    if (const char* dir = std::getenv("HALOGEN_STABILITY_IMAGES")) {
      const std::string at = std::to_string(int64_t(distance)) + ".png";
      render::write_image(rel.image, std::string(dir) + "/far_relative_" + at);
      render::write_image(abs.image, std::string(dir) + "/far_world_" + at);
    }
    std::printf("  %10.0f | %10.5f %7.4f %7.2f %10.2e %9.2e | %10.5f %7.4f %7.2f %10.2e %9.2e\n", distance,
                r.flip_mean, r.flip_p99, r.psnr, r.position_median, r.position_p99, a.flip_mean, a.flip_p99, a.psnr,
                a.position_median, a.position_p99);
  }
  for (const Error& r : relative) {
    EXPECT_LT(r.flip_mean, 0.002) << "camera-relative at " << r.distance << " m";
    EXPECT_LT(r.position_p99, 1e-4) << "camera-relative at " << r.distance << " m";
  }
  // What is left of the camera-relative error is the cascades' texel grid, fixed in the world:
  // the level moved by a distance that is no whole number of texels meets it at another
  // sub-texel phase. Without the sun's shadows the frames are the same to the bit.
  const Rendered home_unshadowed = fx.render(0.0, true, false);
  int differing = 0;
  for (double distance : distances) {
    const Rendered away = fx.render(distance, true, false);
    differing += render::max_channel_difference(home_unshadowed.image, away.image) != 0 ? 1 : 0;
    differing += std::memcmp(home_unshadowed.view_positions.data(), away.view_positions.data(),
                             away.view_positions.size() * sizeof(glm::vec3)) != 0;  // NaN where no geometry
  }
  EXPECT_EQ(differing, 0) << "camera-relative frames without the cascades differ from the level at the origin";
  // The baseline breaks, and more the farther it goes (the curve the test documents).
  const Error& far = absolute.back();
  EXPECT_GT(far.flip_mean, 0.05) << "the world-origin baseline at 1e6 m was expected to be visibly wrong";
  EXPECT_GT(far.position_median, 0.01);
  EXPECT_GT(absolute[6].position_median, 10.0 * absolute[2].position_median) << "1e5 against 1e3";

  if (const char* path = std::getenv("HALOGEN_STABILITY_JSON")) {
    std::ofstream out(path);
    out << "{\"width\": " << kW << ", \"height\": " << kH << ", \"rows\": [\n";
    for (std::size_t i = 0; i < relative.size(); ++i)
      for (int mode = 0; mode < 2; ++mode) {
        const Error& e = mode == 0 ? relative[i] : absolute[i];
        out << "  {\"distance\": " << e.distance << ", \"mode\": \"" << (mode == 0 ? "camera_relative" : "world_origin")
            << "\", \"flip_mean\": " << e.flip_mean << ", \"flip_p99\": " << e.flip_p99
            << ", \"psnr\": " << (std::isfinite(e.psnr) ? e.psnr : 999.0) << ", \"position_median\": " << e.position_median
            << ", \"position_p99\": " << e.position_p99 << "}" << (i + 1 == relative.size() && mode == 1 ? "\n" : ",\n");
      }
    out << "]}\n";
  }
}

// The cascades at 1e5 m under sub-texel camera motion (the shimmer metric of
// tests/render/sun_shadow_test.cpp, here through camera-relative frames, where the frame's
// origin moves with the camera every frame). Per frame pair and cascade: whether the cascade
// moved (its centre in whole world texels, SunShadow::texel_centre) and how many of its
// texels changed by more than one D16 step.
struct Shimmer {
  int moves = 0;           // cascade frames whose texel centre changed
  int changed_still = 0;   // of the others, those whose map changed beyond one step anywhere
  uint32_t worst_still = 0;  // the most texels changed beyond one step in a cascade that did not move
  std::array<int, render::kMaxCascades> changed_per_cascade{};
  int pairs = 0;
};

Shimmer run_shimmer(Fixture& fx, double distance, bool snap_in_world) {
  ecs::Registry r;
  fx.level.spawn(r, placement(distance), true);
  Shimmer out;
  std::vector<uint16_t> previous;
  render::SunShadow previous_cascades;
  for (int i = 0; i < 40; ++i) {
    // 0.1 mm sideways and 0.075 mm back per frame: 5 mm in all, under a texel of the finest
    // cascade (asserted below).
    render::FrameDescription f =
        fx.extract(r, camera_at(placement(distance), glm::dvec3(1e-4 * i, 0.0, -7.5e-5 * i)), true);
    if (!snap_in_world) {  // the grid in the frame's space, as if its origin were the world's
      const render::SunShadow frame_space = render::compute_sun_shadow(f.view, f.suns[0], 0, glm::dvec3(0.0));
      f.sun_shadow.view_proj = frame_space.view_proj;
      f.sun_shadow.texel_centre = frame_space.texel_centre;
    }
    fx.renderer.render(f, *fx.scene);
    std::vector<uint16_t> map = fx.renderer.read_cascade_map();
    if (i > 0)
      for (uint32_t c = 0; c < f.sun_shadow.count; ++c) {
        ++out.pairs;
        if (f.sun_shadow.texel_centre[c] != previous_cascades.texel_centre[c]) {
          ++out.moves;
          continue;
        }
        uint32_t changed = 0;
        const uint32_t x0 = (c % 2) * render::kCascadeSize, y0 = (c / 2) * render::kCascadeSize;
        for (uint32_t y = y0; y < y0 + render::kCascadeSize; ++y)
          for (uint32_t x = x0; x < x0 + render::kCascadeSize; ++x)
            changed += std::abs(int(map[y * 1024 + x]) - int(previous[y * 1024 + x])) > 1 ? 1 : 0;
        out.changed_still += changed > 0 ? 1 : 0;
        out.changed_per_cascade[c] += changed > 0 ? 1 : 0;
        out.worst_still = std::max(out.worst_still, changed);
      }
    previous = std::move(map);
    previous_cascades = f.sun_shadow;
  }
  return out;
}

TEST_F(VulkanTest, FarFromTheOriginCascadesKeepTheirTexelGridUnderSubTexelMotion) {
  Fixture fx(context());
  {
    ecs::Registry r;
    fx.level.spawn(r, placement(1e5), true);
    const render::FrameDescription f = fx.extract(r, camera_at(placement(1e5)), true);
    ASSERT_GT(f.sun_shadow.texel_world[0], 0.006f) << "the motion must stay under a texel of the finest cascade";
  }
  const Shimmer world = run_shimmer(fx, 1e5, true);
  const Shimmer frame_space = run_shimmer(fx, 1e5, false);
  std::printf("cascades at 1e5 m, %d cascade frames of sub-texel motion: snapped in the world: %d whole-texel moves, "
              "%d of the rest changed (at most %u texels by more than one step); snapped in the frame's space: %d "
              "moves, %d of the rest changed (at most %u texels; per cascade %d %d %d %d of 39)\n",
              world.pairs, world.moves, world.changed_still, world.worst_still, frame_space.moves,
              frame_space.changed_still, frame_space.worst_still, frame_space.changed_per_cascade[0],
              frame_space.changed_per_cascade[1], frame_space.changed_per_cascade[2], frame_space.changed_per_cascade[3]);
  EXPECT_LE(world.moves, 2 * 4) << "more than two whole-texel moves per cascade";
  EXPECT_EQ(world.changed_still, 0) << "a cascade that did not move changed its map: the grid is not fixed in the world";
  // With the grid following the camera, the cascades holding casters change on nearly every
  // frame (the nearest one sees only empty floor here, and stays blank).
  EXPECT_GE(*std::max_element(frame_space.changed_per_cascade.begin(), frame_space.changed_per_cascade.end()), 35)
      << "snapping in the frame's space was expected to shimmer";
}

}  // namespace
}  // namespace halogen::gameplay
