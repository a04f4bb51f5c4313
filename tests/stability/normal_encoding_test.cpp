// Stability, normals (docs/STABILITY.md "Normals"). The talk's G-buffer stores a view-space
// normal's X and Y in RG16F and rebuilds Z = +sqrt(1 - x^2 - y^2): it assumes every visible
// surface faces the view axis. In a perspective view a surface only has to face its own eye
// ray, so near the screen's edges visible normals can point away from the axis (z < 0), where
// the rebuilt normal is mirrored. Measured here, in RG16F storage:
//   - the angular error of the talk's encoding and of octahedral over the sphere;
//   - how much of the visible hemisphere has z < 0 at vertical fields of view 60..110
//     (16:9), per screen position;
//   - on real frames of the sandbox level (the courtyard fight, tick 240) at those fields of
//     view: the share of geometry pixels with z < 0 and the talk's mean error over the frame.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <glm/gtc/packing.hpp>
#include <gtest/gtest.h>

#include "halogen/render/deferred_renderer.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/shared/gbuffer_encoding.h"
#include "halogen/sandbox/game.h"
#include "halogen/sandbox/replay.h"
#include "halogen/sandbox/replay_runner.h"
#include "halogen/spu_jobs/scheduler.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen {
namespace {

using testing::VulkanTest;

using glm::vec2;
using glm::vec3;

float half_round(float x) { return glm::unpackHalf1x16(glm::packHalf1x16(x)); }
vec2 rg16f(vec2 e) { return {half_round(e.x), half_round(e.y)}; }
double angle_deg(vec3 a, vec3 b) {
  return glm::degrees(std::acos(std::clamp(double(glm::dot(glm::normalize(a), glm::normalize(b))), -1.0, 1.0)));
}

vec3 talk_round_trip(vec3 n) { return encoding::decode_normal(rg16f(encoding::encode_normal(n))); }
vec3 octahedral_round_trip(vec3 n) {
  return encoding::decode_normal_octahedral(rg16f(encoding::encode_normal_octahedral(n)));
}

// Evenly spread unit vectors (a Fibonacci lattice).
std::vector<vec3> sphere(int n) {
  std::vector<vec3> out;
  const double golden = 3.14159265358979 * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z);
    out.push_back(vec3(float(r * std::cos(golden * i)), float(r * std::sin(golden * i)), float(z)));
  }
  return out;
}

struct Error {
  double mean = 0.0, max = 0.0;
  int count = 0;
  void add(double e) {
    mean += e;
    max = std::max(max, e);
    ++count;
  }
  double average() const { return count ? mean / count : 0.0; }
};

TEST(StabilityNormals, EncodingErrorOverTheSphereInRG16F) {
  Error talk_front, talk_rim, talk_back, octahedral;
  for (const vec3& n : sphere(200000)) {
    const double t = angle_deg(n, talk_round_trip(n));
    (n.z >= 0.1f ? talk_front : n.z >= 0.0f ? talk_rim : talk_back).add(t);
    octahedral.add(angle_deg(n, octahedral_round_trip(n)));
  }
  std::printf("RG16F angular error, degrees (mean / max):\n");
  std::printf("  talk, z >= 0.1      %.5f / %.5f\n", talk_front.average(), talk_front.max);
  std::printf("  talk, 0 <= z < 0.1  %.5f / %.5f\n", talk_rim.average(), talk_rim.max);
  std::printf("  talk, z < 0         %.3f / %.3f\n", talk_back.average(), talk_back.max);
  std::printf("  octahedral, all     %.5f / %.5f\n", octahedral.average(), octahedral.max);
  // Measured: talk 0.012 / 0.17 for z >= 0.1, 0.19 / 1.35 at the rim (z = sqrt(1 - x^2 - y^2)
  // loses its digits as x^2 + y^2 -> 1), 65 / 180 behind; octahedral 0.0058 / 0.059 everywhere.
  EXPECT_LT(talk_front.max, 0.25);
  EXPECT_LT(talk_rim.max, 2.0);
  EXPECT_GT(talk_back.average(), 45.0) << "the talk's encoding cannot keep z < 0";
  EXPECT_LT(octahedral.max, 0.08);
  EXPECT_LT(octahedral.max, talk_front.max) << "octahedral RG16F is finer everywhere, in the same 32 bits";
}

// For each screen position, visible normals are the hemisphere facing its eye ray; the share of
// that hemisphere with z < 0 (uniform over the hemisphere), averaged over the screen, and the
// most negative z seen (at the corners).
TEST(StabilityNormals, VisibleNormalsFacingAwayFromTheViewAxisGrowWithTheFieldOfView) {
  const std::vector<vec3> directions = sphere(4000);
  double previous = -1.0;
  std::printf("vertical FOV  share of visible normals with z < 0  lowest z\n");
  for (float fov : {60.0f, 75.0f, 90.0f, 110.0f}) {
    const float ty = std::tan(glm::radians(fov) * 0.5f), tx = ty * 16.0f / 9.0f;
    int behind = 0, visible = 0;
    float lowest = 1.0f;
    for (int py = 0; py < 18; ++py)
      for (int px = 0; px < 32; ++px) {
        const vec3 ray = glm::normalize(vec3(((px + 0.5f) / 32.0f * 2.0f - 1.0f) * tx, ((py + 0.5f) / 18.0f * 2.0f - 1.0f) * ty, -1.0f));
        for (const vec3& n : directions) {
          if (glm::dot(n, ray) >= 0.0f) continue;  // faces away from the eye: not visible
          ++visible;
          if (n.z < 0.0f) ++behind;
          lowest = std::min(lowest, n.z);
        }
      }
    const double share = double(behind) / visible;
    std::printf("  %5.0f        %.4f                              %.3f\n", fov, share, lowest);
    EXPECT_GT(share, previous) << fov;
    previous = share;
  }
  EXPECT_GT(previous, 0.1) << "at 110 degrees a large part of the visible normals point away from the axis";
}

// Real frames: the courtyard fight at tick 240, rendered in the reference precision (its
// octahedral RG32F normals keep z's sign) at four fields of view. For each: the share of
// geometry pixels whose normal has z < 0, and the talk's angular error on them and on the frame.
TEST_F(VulkanTest, RealFramesShowNormalsFacingAwayFromTheViewAxis) {
  const std::string path = std::string(HALOGEN_TEST_REPLAY_DIR) + "/courtyard_fight.hreplay";
  const sandbox::Replay replay = sandbox::load_replay(path);
  render::PipelineCache cache(context(), "");
  render::RendererDesc desc{320, 180};
  desc.precision = render::GBufferPrecision::reference;
  render::DeferredRenderer renderer(context(), cache, desc);
  std::printf("vertical FOV  pixels with z < 0  talk's error on them (mean deg)  over the frame\n");
  for (float fov : {60.0f, 75.0f, 90.0f, 110.0f}) {
    sandbox::Level level = sandbox::load_replay_level(replay, path, 16.0f / 9.0f);
    level.camera.yfov = glm::radians(fov);
    const render::DecalSet decals = level.decals;
    const auto scene = renderer.upload(level.asset, &level.lightmaps);
    if (!decals.kinds.empty()) renderer.set_decals(decals);
    jobs::JobScheduler jobs(jobs::SchedulerConfig{});
    sandbox::Game game(std::move(level), jobs, replay.tick_seconds);
    render::FrameDescription f;
    const jobs::JobStatus status = jobs.run_main([&] {
      for (uint64_t t = 0; t < 240; ++t) game.tick(replay.inputs[t]);
      game.extract_tick(16.0f / 9.0f, f);
    });
    ASSERT_TRUE(status.ok()) << status.message;
    renderer.render(f, *scene);
    const render::HostImage rt1 = renderer.read_gbuffer(1);
    const std::vector<float> depth = renderer.read_depth();
    ASSERT_EQ(rt1.type, render::PixelType::f32);
    const auto* texels = reinterpret_cast<const float*>(rt1.pixels.data());
    int geometry = 0, behind = 0;
    Error on_behind, frame;
    for (std::size_t i = 0; i < depth.size(); ++i) {
      if (depth[i] <= 0.0f) continue;  // reversed Z: the background
      const vec3 n = encoding::decode_normal_octahedral(vec2(texels[2 * i], texels[2 * i + 1]));
      const double e = angle_deg(n, talk_round_trip(n));
      ++geometry;
      frame.add(e);
      if (n.z < 0.0f) {
        ++behind;
        on_behind.add(e);
      }
    }
    ASSERT_GT(geometry, 1000);
    const double share = double(behind) / geometry;
    std::printf("  %5.0f        %.4f             %.2f                            %.3f\n", fov, share,
                on_behind.average(), frame.average());
    // Measured before the level's normal maps: 0.16 to 0.51 % of the pixels, 6.6 to 7.0 degrees
    // wrong on average (the mirror image of a grazing normal), 0.07 to 0.12 degrees over the
    // frame. With them (session 13: the tiling materials tilt every box's normals): 1.9 % at 60
    // degrees to 3.6 % at 110, 3.7 to 6.4 degrees on them, 0.11 to 0.29 over the frame.
    EXPECT_GT(share, 0.0005) << fov;
    EXPECT_LT(share, 0.08) << fov;
    EXPECT_GT(on_behind.average(), 2.0) << fov;
    EXPECT_LT(frame.average(), 0.5) << fov;
  }
}

}  // namespace
}  // namespace halogen
