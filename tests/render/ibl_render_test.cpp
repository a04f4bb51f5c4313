// Image-based lighting through extraction and on the device (issue 21, label `ibl`): the IBL job
// lights objects without lightmaps from the nearest probes, the same for one and two workers,
// keeps a map when nothing changed, and changes an object's light continuously as it walks from
// a red-lit into a blue-lit probe region; the geometry pass draws the map (and the nine
// coefficients, the comparison), red where a sphere faces the red light, blue where it faces the
// blue (golden), and records no upload without IBL.
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "halogen/ecs/registry.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/extraction.h"
#include "halogen/gameplay/transform_system.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/draw_tree.h"
#include "halogen/render/error.h"
#include "halogen/render/host_image.h"
#include "halogen/render/ibl.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/spu_jobs/scheduler.h"
#include "halogen/testing/golden.h"
#include "halogen/testing/vulkan_test.h"
#include "ibl_test_helpers.h"

namespace halogen::render {
namespace {

using testing::VulkanTest;
using namespace ibl_test;
constexpr uint32_t kW = 160, kH = 120;

// Light from +x red, from -x blue, a little white from above.
Sh9 red_blue_environment() {
  Sh9 sh;
  sh_add_directional(sh, glm::vec3(1, 0, 0), glm::vec3(0.9f, 0.05f, 0.05f));
  sh_add_directional(sh, glm::vec3(-1, 0, 0), glm::vec3(0.05f, 0.05f, 0.9f));
  sh_add_directional(sh, glm::vec3(0, 1, 0), glm::vec3(0.15f));
  return sh;
}


// A sphere at the origin seen from +z, lit only by `sh` through its IBL (ambient zero).
FrameDescription sphere_frame(const SceneAsset& asset, const GpuScene& scene, const Sh9& sh) {
  FrameDescription f;
  f.view = make_view(glm::inverse(glm::lookAt(glm::vec3(0, 0, 3.2f), glm::vec3(0.0f), glm::vec3(0, 1, 0))), 0.8f,
                     float(kW) / float(kH), 0.1f, 20.0f);
  scene.append_draws(asset, glm::mat4(1.0f), f.opaque);
  f.ambient = glm::vec3(0.0f);
  const Sh9 view_sh = sh_rotate(sh, glm::mat3(f.view.view));
  f.ibl_sh = {view_sh};
  f.ibl_maps = {encode_ibl_map(view_sh)};
  for (DrawPart& p : f.opaque) p.ibl = 0;
  return f;
}

SceneAsset sphere_asset() {
  SceneAsset s;
  add_sphere(s, 1.0f, 24, 48, glm::mat4(1.0f), add_material(s, matte(glm::vec3(0.8f))));
  return s;
}

TEST_F(VulkanTest, ASphereLitByItsIblIsRedTowardsTheRedLightAndBlueTowardsTheBlueAndMatchesGolden) {
  Fixture fx(context(), kW, kH);
  const SceneAsset asset = sphere_asset();
  const auto scene = fx.renderer.upload(asset);
  const FrameDescription f = sphere_frame(asset, *scene, red_blue_environment());
  const FrameStats stats = fx.renderer.render(f, *scene);
  ASSERT_NE(stats.pass("ibl_upload"), nullptr);
  EXPECT_TRUE(stats.pass("ibl_upload")->recorded);
  const HostImage map_image = fx.renderer.read_output();
  const glm::vec3 right = pixel(map_image, kW / 2 + 30, kH / 2), left = pixel(map_image, kW / 2 - 30, kH / 2);
  EXPECT_GT(right.r, 3.0f * right.b) << right.r << " " << right.b;
  EXPECT_GT(left.b, 3.0f * left.r) << left.r << " " << left.b;
  const auto r = testing::check_golden("ibl_sphere_red_blue", map_image);
  EXPECT_TRUE(r.passed) << r.message;

  // The nine coefficients per pixel: no atlas, the same light within the 8x8 map's error.
  fx.renderer.settings().ibl_map = false;
  const FrameStats sh_stats = fx.renderer.render(f, *scene);
  EXPECT_FALSE(sh_stats.pass("ibl_upload")->recorded);
  EXPECT_EQ(sh_stats.pass("ibl_upload")->culled, "no work: IBL from SH coefficients: no atlas");
  const HostImage sh_image = fx.renderer.read_output();
  write_image(sh_image, testing::test_output_dir() + "/ibl_sphere_sh.png");
  double worst = 0.0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      const glm::vec3 d = glm::abs(pixel(map_image, x, y) - pixel(sh_image, x, y));
      worst = std::max(worst, double(std::max({d.r, d.g, d.b})));
    }
  EXPECT_GT(worst, 0.0) << "the two paths drew the same bits: one of them is not in use";
  // Measured: 35 of 255 at most, on the sphere's lower flanks, where the map's bilinear steps
  // across an octahedral texel most unlike the SH's curve (docs/BENCHMARKS.md "Pre-baked light").
  EXPECT_LT(worst, 0.16) << "map and coefficients differ by " << worst * 255.0 << " of 255";
}

TEST_F(VulkanTest, AFrameWithoutIblRecordsNoUploadAndPartsWithoutIblKeepTheAmbientTerm) {
  Fixture fx(context(), kW, kH);
  const SceneAsset asset = sphere_asset();
  const auto scene = fx.renderer.upload(asset);
  FrameDescription f = sphere_frame(asset, *scene, red_blue_environment());
  f.ibl_maps.clear();
  f.ibl_sh.clear();
  for (DrawPart& p : f.opaque) p.ibl = kNoIbl;
  f.ambient = glm::vec3(0.4f);
  const FrameStats stats = fx.renderer.render(f, *scene);
  EXPECT_FALSE(stats.pass("ibl_upload")->recorded);
  EXPECT_EQ(stats.pass("ibl_upload")->culled, "no work: no IBL maps");
  const glm::vec3 right = pixel(fx.renderer.read_output(), kW / 2 + 30, kH / 2);
  EXPECT_NEAR(right.r, right.b, 1.5f / 255.0f);  // grey: the ambient term alone
  // A part naming a map the frame does not have is refused before anything is recorded.
  f.opaque[0].ibl = 3;
  EXPECT_THROW(fx.renderer.render(f, *scene), Error);
}

}  // namespace
}  // namespace halogen::render

namespace halogen::gameplay {
namespace {

// A red-lit probe region (x < 0) and a blue-lit one (x > 0), 1 m apart in a 2 m wide corridor,
// and one sphere entity walking along the corridor.
struct ProbeCorridor {
  render::SceneAsset asset;
  std::vector<render::DrawTree> trees;
  ecs::Registry registry;
  ecs::Entity walker;

  ProbeCorridor() {
    render::MaterialAsset m;
    m.base_color = glm::vec4(0.8f, 0.8f, 0.8f, 1.0f);
    m.metallic = 0.0f;
    const uint32_t mesh = render::add_sphere(asset, 0.4f, 12, 24, glm::mat4(1.0f), render::add_material(asset, m));
    trees.push_back(render::single_mesh_tree(asset, mesh));
    asset.instances.clear();
    for (int x = -6; x <= 6; ++x)
      for (int z = -1; z <= 1; ++z) {
        if (x == 0) continue;
        ProbeComponent p;
        p.position = glm::dvec3(x, 1.0, z);
        p.radius = 3.0f;
        p.baked = true;
        p.sh = render::sh_constant(x < 0 ? glm::vec3(0.8f, 0.1f, 0.1f) : glm::vec3(0.1f, 0.1f, 0.8f)).c;
        registry.emplace<ProbeComponent>(registry.create(), p);
      }
    walker = registry.create();
    registry.emplace<Transform>(walker, Transform{glm::dvec3(-5.0, 1.0, 0.0)});
    registry.emplace<WorldTransform>(walker);
    registry.emplace<MeshRenderer>(walker, MeshRenderer{0, false});  // moves: no decals
    update_world_transforms(registry);
  }
  void walk_to(double x) {
    registry.write<Transform>(walker).position.x = x;
    update_world_transforms(registry);
  }
};

CameraView corridor_camera() {
  CameraView c;
  c.world = glm::inverse(glm::lookAt(glm::dvec3(0.0, 2.0, 9.0), glm::dvec3(0.0, 1.0, 0.0), glm::dvec3(0, 1, 0)));
  c.aspect = 4.0f / 3.0f;
  c.zfar = 60.0f;
  return c;
}

// The light at the walker's front (view +z) on each frame of a walk from x = -5 to 5 at `speed`
// metres a second, 60 frames a second; the largest change between two frames, and the first and
// last light.
struct Walk {
  float worst = 0.0f;
  glm::vec3 first{0.0f}, last{0.0f};
  int frames = 0;
};
Walk walk(ProbeCorridor& level, double speed) {
  jobs::SchedulerConfig config;
  config.threads = 2;
  jobs::JobScheduler scheduler(config);
  FrameExtractor extractor;
  extractor.set_ambient(glm::vec3(0.05f));
  const CameraView camera = corridor_camera();
  Walk w;
  for (double x = -5.0; x <= 5.0; x += speed / 60.0, ++w.frames) {
    level.walk_to(x);
    render::FrameDescription frame;
    ExtractionStats stats;
    EXPECT_TRUE(scheduler.run_main([&] { extractor.extract(scheduler, level.registry, level.trees, camera, frame, stats); }).ok());
    if (frame.ibl_maps.size() != 1u || frame.opaque.size() != 1u || frame.opaque[0].ibl != 0 || stats.probes != 36u) {
      ADD_FAILURE() << "x " << x << ": " << frame.ibl_maps.size() << " maps, " << stats.probes << " probes";
      return w;
    }
    const glm::vec3 c = render::sh_cosine_mean(frame.ibl_sh[0], glm::vec3(0, 0, 1));
    if (w.frames > 0) w.worst = std::max(w.worst, glm::length(c - w.last));
    else w.first = c;
    w.last = c;
  }
  return w;
}

TEST(IblExtraction, AnObjectWalkingFromARedIntoABlueProbeRegionChangesColourWithoutAStep) {
  ProbeCorridor level;
  const Walk pace = walk(level, 1.4);  // walking pace
  EXPECT_GT(pace.frames, 400);
  EXPECT_GT(pace.first.r, 4.0f * pace.first.b);
  EXPECT_GT(pace.last.b, 4.0f * pace.last.r);
  // Red to blue is a change of |(0.7, 0, -0.7)| = 0.99, most of it over the metre between the
  // regions: at walking pace no frame changes by more than 8 % of it (measured: 6.4 %, at x = 0).
  const float change = glm::length(glm::vec3(0.7f, 0.0f, -0.7f));
  EXPECT_LT(pace.worst, 0.08f * change) << "a step of " << pace.worst;
  // Continuous, not merely small: at a tenth of the pace the largest change is about a tenth
  // (a jump in the blend would stay the same size however slowly the walker moved).
  const Walk slow = walk(level, 0.14);
  EXPECT_LT(slow.worst, 0.15f * pace.worst) << "slow " << slow.worst << " against " << pace.worst;
}

TEST(IblExtraction, MapsAreTheSameForOneAndTwoWorkersAndKeptWhenNothingChanged) {
  ProbeCorridor level;
  level.walk_to(-0.3);
  render::IblMap maps[2];
  for (uint32_t workers : {1u, 2u}) {
    jobs::SchedulerConfig config;
    config.threads = workers;
    jobs::JobScheduler scheduler(config);
    FrameExtractor extractor;
    render::FrameDescription frame;
    ExtractionStats stats;
    auto run = [&] {
      ASSERT_TRUE(scheduler.run_main([&] { extractor.extract(scheduler, level.registry, level.trees, corridor_camera(), frame, stats); }).ok());
    };
    run();
    ASSERT_EQ(frame.ibl_maps.size(), 1u);
    maps[workers - 1] = frame.ibl_maps[0];
    EXPECT_EQ(stats.ibl_maps_reused, 0u);
    run();  // nothing moved, the probes are the same: last frame's map
    EXPECT_EQ(stats.ibl_objects, 1u);
    EXPECT_EQ(stats.ibl_maps_reused, 1u);
    EXPECT_EQ(frame.ibl_maps[0], maps[workers - 1]);
    // A probe changes: every map is made again.
    ecs::Entity probe{};
    bool found = false;
    level.registry.view<ProbeComponent>().each([&](ecs::Entity e, ProbeComponent&) {
      if (!found) probe = e, found = true;
    });
    level.registry.write<ProbeComponent>(probe).radius += 0.5f;
    run();
    EXPECT_EQ(stats.ibl_maps_reused, 0u);
    level.registry.write<ProbeComponent>(probe).radius -= 0.5f;
    // A lightmapped object gets no IBL, and with IBL off no object does.
    extractor.set_lightmaps({{{frame.opaque[0].primitive, 7}}});
    update_world_transforms(level.registry);  // at rest: a moving object keeps the IBL whatever its lightmap
    level.registry.write<MeshRenderer>(level.walker).lightmaps = 0;
    run();
    EXPECT_TRUE(frame.ibl_maps.empty());
    EXPECT_EQ(frame.opaque[0].ibl, render::kNoIbl);
    EXPECT_EQ(frame.opaque[0].lightmap, 7);
    level.registry.write<MeshRenderer>(level.walker).lightmaps = MeshRenderer::kNoLightmaps;
  }
  EXPECT_EQ(maps[0], maps[1]);
}

TEST(IblExtraction, TheProbesLightStaysInTheWorldAsTheCameraTurns) {
  // Every probe lit red from world +x: the view-space light towards the camera (+z in view) is
  // red when the camera looks along -x (world +x behind it) and dark when it looks along +x.
  ProbeCorridor level;
  level.registry.view<ProbeComponent>().each([](ProbeComponent& p) {
    render::Sh9 sh;
    render::sh_add_directional(sh, glm::vec3(1, 0, 0), glm::vec3(0.9f, 0.1f, 0.1f));
    p.sh = sh.c;
  });
  level.walk_to(0.5);
  jobs::JobScheduler scheduler(jobs::SchedulerConfig{});
  FrameExtractor extractor;
  glm::vec3 towards_camera[2];
  for (int side = 0; side < 2; ++side) {
    CameraView c = corridor_camera();
    const glm::dvec3 eye = side == 0 ? glm::dvec3(6.0, 1.0, 0.0) : glm::dvec3(-5.0, 1.0, 0.0);
    c.world = glm::inverse(glm::lookAt(eye, glm::dvec3(0.5, 1.0, 0.0), glm::dvec3(0, 1, 0)));
    render::FrameDescription frame;
    ExtractionStats stats;
    ASSERT_TRUE(scheduler.run_main([&] { extractor.extract(scheduler, level.registry, level.trees, c, frame, stats); }).ok());
    ASSERT_EQ(frame.ibl_sh.size(), 1u);
    towards_camera[side] = render::sh_cosine_mean(frame.ibl_sh[0], glm::vec3(0, 0, 1));
  }
  // From +x the camera sees the lit side; from -x the dark one (what is left there is the nine
  // coefficients' ringing of a delta, 6 % of the lit side).
  EXPECT_GT(towards_camera[0].r, 0.5f) << towards_camera[0].r;
  EXPECT_LT(towards_camera[1].r, 0.1f * towards_camera[0].r) << towards_camera[1].r;
}

}  // namespace
}  // namespace halogen::gameplay
