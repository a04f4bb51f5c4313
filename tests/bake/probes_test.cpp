// The probe baker (bake/probes.h): SH bands 0 to 2 against the irradiance traced directly
// (Ramamoorthi and Hanrahan's ~1 % average error is the anchor), the same coefficients for 1
// and 2 workers, and bad input.
#include <cmath>
#include <cstring>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/bake/error.h"
#include "halogen/bake/probes.h"
#include "halogen/bake/trace_scene.h"
#include "halogen/spu_jobs/scheduler.h"
#include "test_scenes.h"

namespace halogen::bake {
namespace {

using testing::matte;

jobs::SchedulerConfig workers(uint32_t n) {
  jobs::SchedulerConfig c;
  c.threads = n;
  return c;
}

// Unit normals spread evenly over the sphere (a Fibonacci lattice).
std::vector<glm::vec3> normals(uint32_t n) {
  std::vector<glm::vec3> out;
  for (uint32_t i = 0; i < n; ++i) {
    const float z = 1.0f - 2.0f * (float(i) + 0.5f) / float(n), r = std::sqrt(1.0f - z * z);
    const float phi = 2.39996323f * float(i);
    out.push_back({r * std::cos(phi), z, r * std::sin(phi)});
  }
  return out;
}

StaticLights sky_only() {
  StaticLights l;
  l.sky.enabled = true;
  return l;
}

// The mean and largest |SH - traced| / traced over the normals, per colour channel's luminance.
std::pair<double, double> sh_error(const Sh9& sh, const TraceScene& scene, const StaticLights& lights, glm::vec3 p,
                                   uint32_t samples, uint32_t bounces) {
  double sum = 0.0, worst = 0.0;
  const auto ns = normals(48);
  for (const glm::vec3& n : ns) {
    const glm::vec3 traced = traced_cosine_mean(scene, lights, p, n, samples, bounces, 7);
    const glm::vec3 projected = sh_cosine_mean(sh, n);
    const double t = glm::dot(traced, glm::vec3(0.2126f, 0.7152f, 0.0722f));
    const double e = std::abs(glm::dot(projected - traced, glm::vec3(0.2126f, 0.7152f, 0.0722f))) / std::max(t, 1e-6);
    sum += e;
    worst = std::max(worst, e);
  }
  return {sum / double(ns.size()), worst};
}

TEST(Probes, TheSkysIrradianceFromNineCoefficientsIsWithinAFewPercentOfTheTracedOne) {
  const render::SceneAsset empty;
  const TraceScene scene(empty, {});
  const StaticLights lights = sky_only();
  jobs::JobScheduler jobs(workers(2));
  ProbeBakeSettings settings;
  settings.samples = 16384;
  const glm::vec3 p(0.0f, 1.0f, 0.0f);
  const ProbeBake bake = bake_probes(jobs, scene, lights, std::span(&p, 1), settings);
  ASSERT_TRUE(bake.complete);
  const auto [mean, worst] = sh_error(bake.probes[0], scene, lights, p, 16384, 0);
  std::printf("sky only: SH irradiance error mean %.3f %%, largest %.3f %%\n", 100.0 * mean, 100.0 * worst);
  EXPECT_LT(mean, 0.02);
  EXPECT_LT(worst, 0.05);
}

// A floor, a wall and a box under a sun and a point light, with the sky: shadows, bounces and
// the sun's delta all go through the projection.
struct Room {
  render::SceneAsset asset;
  StaticLights lights;
  Room() {
    const uint32_t grey = render::add_material(asset, matte(glm::vec3(0.6f)));
    const uint32_t red = render::add_material(asset, matte({0.8f, 0.2f, 0.1f}));
    render::add_plane(asset, 20.0f, glm::mat4(1.0f), grey);
    render::add_box(asset, {3.0f, 2.0f, 0.2f}, glm::translate(glm::mat4(1.0f), {0.0f, 2.0f, -2.0f}), red);
    render::add_box(asset, {0.5f, 0.5f, 0.5f}, glm::translate(glm::mat4(1.0f), {1.5f, 0.5f, 0.5f}), grey);
    lights.sky.enabled = true;
    render::DirectionalLight sun;
    sun.direction = glm::normalize(glm::vec3(0.3f, -1.0f, 0.5f));
    sun.intensity = 1.5f;
    lights.suns.push_back(sun);
    render::LocalLight point;
    point.position = {-1.0f, 1.5f, 1.0f};
    point.radius = 5.0f;
    point.intensity = 2.0f;
    lights.lights.push_back(point);
  }
};

TEST(Probes, ARoomsProbeMatchesTheTracedIrradianceWithinTheBandLimit) {
  const Room room;
  const TraceScene scene(room.asset, TraceScene::instance_parts(room.asset));
  jobs::JobScheduler jobs(workers(2));
  ProbeBakeSettings settings;
  settings.samples = 4096;
  settings.bounces = 1;
  const glm::vec3 p(0.5f, 1.2f, 0.0f);
  const ProbeBake bake = bake_probes(jobs, scene, room.lights, std::span(&p, 1), settings);
  const auto [mean, worst] = sh_error(bake.probes[0], scene, room.lights, p, 4096, 1);
  std::printf("room: SH irradiance error mean %.2f %%, largest %.2f %% (%.2f s, %llu rays)\n", 100.0 * mean, 100.0 * worst,
              bake.seconds, static_cast<unsigned long long>(bake.rays));
  // A sun seen directly is a delta: nine coefficients ring around it (Ramamoorthi and Hanrahan's
  // worst case), so the bound is wider than the sky's.
  EXPECT_LT(mean, 0.10);
}

TEST(Probes, TheCoefficientsAreTheSameBitForBitWithOneOrTwoWorkers) {
  const Room room;
  const TraceScene scene(room.asset, TraceScene::instance_parts(room.asset));
  const std::vector<glm::vec3> positions = {{0.0f, 1.0f, 0.0f}, {1.5f, 1.5f, 0.5f}, {-2.0f, 0.5f, 2.0f}};
  ProbeBakeSettings settings;
  settings.samples = 300;
  auto bake = [&](uint32_t threads) {
    jobs::JobScheduler jobs(workers(threads));
    return bake_probes(jobs, scene, room.lights, positions, settings);
  };
  const ProbeBake one = bake(1), two = bake(2);
  ASSERT_EQ(one.probes.size(), 3u);
  EXPECT_EQ(std::memcmp(one.probes.data(), two.probes.data(), sizeof(Sh9) * 3), 0);
  EXPECT_NE(one.probes[0].c[0], one.probes[1].c[0]);
}

TEST(Probes, BadSettingsAndPositionsAreRefusedWithTheirName) {
  const render::SceneAsset empty;
  const TraceScene scene(empty, {});
  jobs::JobScheduler jobs(workers(1));
  const glm::vec3 nan(std::nanf(""), 0.0f, 0.0f);
  try {
    bake_probes(jobs, scene, sky_only(), std::span(&nan, 1), {});
    ADD_FAILURE() << "a NaN probe was baked";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("probe 0 has a non-finite position"), std::string::npos) << e.what();
  }
  ProbeBakeSettings zero;
  zero.samples = 0;
  const glm::vec3 p(0.0f);
  EXPECT_THROW(bake_probes(jobs, scene, sky_only(), std::span(&p, 1), zero), Error);
  EXPECT_TRUE(bake_probes(jobs, scene, sky_only(), {}, {}).probes.empty());
}

TEST(Probes, TheAutomaticGridFillsTheBoundsAndKeepsToItsLimit) {
  const render::Bounds b{{-10.0f, 0.0f, -5.0f}, {10.0f, 4.0f, 5.0f}};
  const auto grid = probe_grid(b, 2.0f, 0.5f, 10000);
  EXPECT_EQ(grid.size(), 10u * 2u * 5u);
  for (const glm::vec3& p : grid) {
    EXPECT_GE(p.x, -9.5f);
    EXPECT_LE(p.y, 3.5f);
  }
  EXPECT_LE(probe_grid(b, 0.1f, 0.5f, 64).size(), 64u);
  EXPECT_TRUE(probe_grid(b, 0.0f, 0.5f, 64).empty());
  // A level's bounds as absurd as a float allows (the scene fuzzer's find: the count per axis
  // overflowed an unsigned int): still within the limit, every probe finite.
  const render::Bounds huge{glm::vec3(-3.0e38f), glm::vec3(3.0e38f)};
  const auto wide = probe_grid(huge, 2.0f, 0.5f, 4096);
  EXPECT_GE(wide.size(), 1u);
  EXPECT_LE(wide.size(), 4096u);
  for (const glm::vec3& p : wide) EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
}

}  // namespace
}  // namespace halogen::bake
