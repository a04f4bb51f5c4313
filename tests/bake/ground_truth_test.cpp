// Ground truth (bake/ground_truth.h) against answers worked out here from the geometry alone:
// the irradiance a point light gives a plane, the outline of a sphere's shadow on a plane;
// then the same image for any worker count, cancellation, and bad input.
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>

#include <gtest/gtest.h>

#include "halogen/bake/error.h"
#include "halogen/bake/ground_truth.h"
#include "halogen/bake/trace_scene.h"
#include "halogen/spu_jobs/scheduler.h"
#include "test_scenes.h"

namespace halogen::bake {
namespace {

using testing::add_uv_sphere;
using testing::look_at;
using testing::matte;

struct CameraRay {
  glm::vec3 origin, direction;
};

// The camera ray through pixel centre (x, y), from the frame's matrices (clip space -> world).
CameraRay camera_ray(const render::View& view, uint32_t w, uint32_t h, uint32_t x, uint32_t y) {
  const glm::mat4 inv = glm::inverse(view.proj * view.view);
  const glm::vec2 ndc((float(x) + 0.5f) / float(w) * 2.0f - 1.0f, (float(y) + 0.5f) / float(h) * 2.0f - 1.0f);
  const glm::vec4 a = inv * glm::vec4(ndc, 0.0f, 1.0f), b = inv * glm::vec4(ndc, 1.0f, 1.0f);
  const glm::vec3 near = glm::vec3(a) / a.w, far = glm::vec3(b) / b.w;
  return {near, glm::normalize(far - near)};
}

// Where a ray meets the plane y = 0 (t < 0: behind).
bool hit_floor(const CameraRay& r, glm::vec3& p) {
  if (r.direction.y >= 0.0f) return false;
  p = r.origin + r.direction * (-r.origin.y / r.direction.y);
  return true;
}

jobs::SchedulerConfig workers(uint32_t n) {
  jobs::SchedulerConfig c;
  c.threads = n;
  return c;
}

TEST(GroundTruth, PointLightOverAPlaneGivesTheExactIrradiance) {
  render::SceneAsset asset;
  render::add_plane(asset, 20.0f, glm::mat4(1.0f), render::add_material(asset, matte(glm::vec3(0.5f))));
  render::FrameDescription frame;
  constexpr uint32_t kW = 128, kH = 96;
  frame.view = look_at({0.0f, 3.0f, 4.0f}, {0.0f, 0.0f, 0.0f}, float(kW) / float(kH));
  frame.ambient = glm::vec3(0.0f);
  render::LocalLight light;
  light.position = {0.3f, 1.5f, -0.2f};
  light.radius = 4.0f;
  light.color = {1.0f, 0.8f, 0.6f};
  light.intensity = 2.0f;
  frame.lights.push_back(light);
  const TraceScene scene(asset, TraceScene::instance_parts(asset));
  jobs::JobScheduler jobs(workers(2));
  GroundTruthSettings settings;
  settings.width = kW;
  settings.height = kH;
  const GroundTruth gt = render_ground_truth(jobs, scene, frame, settings);
  ASSERT_TRUE(gt.complete);

  // E = colour * intensity * (1 - (d / r)^2)^2 * cos(angle of incidence), the renderer's model.
  uint32_t lit = 0;
  double worst = 0.0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      glm::vec3 p;
      const glm::vec3 got = gt.irradiance[y * kW + x];
      if (!hit_floor(camera_ray(frame.view, kW, kH, x, y), p) || std::abs(p.x) > 9.9f || std::abs(p.z) > 9.9f) {
        EXPECT_EQ(got, glm::vec3(0.0f)) << "pixel " << x << ", " << y << " sees no floor";
        continue;
      }
      const glm::vec3 to_light = light.position - p;
      const double d = glm::length(to_light);
      const double falloff = std::max(0.0, 1.0 - d * d / (light.radius * light.radius));
      const double expected = falloff * falloff * (to_light.y / d);
      for (int c = 0; c < 3; ++c) {
        const double want = expected * light.color[c] * light.intensity;
        worst = std::max(worst, std::abs(got[c] - want));
        EXPECT_NEAR(got[c], want, 2e-4 + 1e-4 * want) << "pixel " << x << ", " << y << " channel " << c;
      }
      lit += expected > 0.01 ? 1 : 0;
    }
  EXPECT_GT(lit, kW * kH / 8) << "the light reaches too little of the floor for the test to mean anything";
  std::printf("point light over a plane: %u lit pixels, largest irradiance error %.2e\n", lit, worst);
}

TEST(GroundTruth, ASpheresShadowOnAPlaneFollowsItsAnalyticOutline) {
  render::SceneAsset asset;
  const uint32_t grey = render::add_material(asset, matte(glm::vec3(0.6f)));
  render::add_plane(asset, 20.0f, glm::mat4(1.0f), grey);
  const glm::vec3 centre(0.0f, 1.0f, 0.0f);
  constexpr float kRadius = 0.5f;
  add_uv_sphere(asset, kRadius, centre, grey);
  constexpr uint32_t kW = 192, kH = 192;
  render::FrameDescription frame;
  frame.view = look_at({0.0f, 6.0f, 3.0f}, {0.3f, 0.0f, 0.3f}, 1.0f, 0.8f);
  frame.ambient = glm::vec3(0.0f);
  render::LocalLight light;
  light.position = {-0.6f, 3.0f, -0.4f};
  light.radius = 30.0f;
  frame.lights.push_back(light);
  const TraceScene scene(asset, TraceScene::instance_parts(asset));
  jobs::JobScheduler jobs(workers(2));
  GroundTruthSettings settings;
  settings.width = kW;
  settings.height = kH;
  const GroundTruth gt = render_ground_truth(jobs, scene, frame, settings);
  ASSERT_TRUE(gt.complete);

  // A floor point p is in the shadow iff the segment p -> light passes within the radius of the
  // centre. Pixels whose camera ray meets the sphere, and a band around the outline as wide as
  // the mesh's largest distance inside the true sphere, are not judged.
  const float band = kRadius * (1.0f - std::cos(3.14159265f / 64.0f) * std::cos(3.14159265f / 32.0f));
  uint32_t shadowed = 0, judged = 0, wrong = 0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      const CameraRay r = camera_ray(frame.view, kW, kH, x, y);
      const glm::vec3 oc = r.origin - centre;
      const float b = glm::dot(oc, r.direction), c = glm::dot(oc, oc) - kRadius * kRadius;
      if (b * b - c >= -0.05f) continue;  // the sphere, or close to its silhouette
      glm::vec3 p;
      if (!hit_floor(r, p)) continue;
      const glm::vec3 seg = light.position - p;
      const float t = std::clamp(glm::dot(centre - p, seg) / glm::dot(seg, seg), 0.0f, 1.0f);
      const float distance = glm::length(p + t * seg - centre);
      if (std::abs(distance - kRadius) < 2.0f * band) continue;
      const bool expect_shadow = distance < kRadius;
      const bool got_shadow = gt.irradiance[y * kW + x].r == 0.0f;
      judged += 1;
      shadowed += expect_shadow ? 1 : 0;
      if (expect_shadow != got_shadow) {
        wrong += 1;
        ADD_FAILURE() << "pixel " << x << ", " << y << ": " << (expect_shadow ? "lit inside" : "dark outside")
                      << " the analytic shadow (distance " << distance << " to the centre's line)";
      }
    }
  EXPECT_EQ(wrong, 0u);
  EXPECT_GT(shadowed, 400u) << "the shadow is too small for the test to mean anything";
  std::printf("sphere shadow: %u judged pixels, %u in the analytic shadow, %u wrong\n", judged, shadowed, wrong);
}

// A scene with every kind of light and shadows, jittered samples: what the seeds must pin down.
struct BusyScene {
  render::SceneAsset asset;
  render::FrameDescription frame;
  BusyScene() {
    const uint32_t grey = render::add_material(asset, matte(glm::vec3(0.6f)));
    const uint32_t red = render::add_material(asset, matte(glm::vec3(0.8f, 0.2f, 0.1f), 0.3f, 0.5f));
    render::add_plane(asset, 20.0f, glm::mat4(1.0f), grey);
    render::add_box(asset, {0.5f, 0.5f, 0.5f}, glm::translate(glm::mat4(1.0f), {-1.0f, 0.5f, 0.0f}), red);
    add_uv_sphere(asset, 0.6f, {1.0f, 0.6f, 0.3f}, red, 24, 12);
    frame.view = look_at({0.0f, 3.0f, 5.0f}, {0.0f, 0.3f, 0.0f}, 1.5f);
    frame.opaque = TraceScene::instance_parts(asset);
    render::LocalLight point;
    point.position = {0.0f, 2.0f, 1.0f};
    point.radius = 6.0f;
    point.cast_shadows = true;
    render::LocalLight spot = point;
    spot.type = render::LocalLightType::spot;
    spot.position = {2.0f, 3.0f, 2.0f};
    spot.direction = glm::normalize(glm::vec3(-0.6f, -1.0f, -0.6f));
    spot.color = {0.4f, 0.6f, 1.0f};
    frame.lights = {point, spot};
    render::DirectionalLight sun;
    sun.direction = glm::normalize(glm::vec3(0.4f, -1.0f, -0.3f));
    sun.intensity = 0.8f;
    frame.suns.push_back(sun);
    frame.sky.enabled = true;
  }
};

GroundTruth busy_render(uint32_t threads, const RunControl& control = {}) {
  static const BusyScene busy;
  const TraceScene scene = TraceScene::of_frame(busy.asset, busy.frame);
  jobs::JobScheduler jobs(workers(threads));
  GroundTruthSettings settings;
  settings.width = 96;
  settings.height = 64;
  settings.samples_per_pixel = 4;
  settings.tile_size = 8;
  return render_ground_truth(jobs, scene, busy.frame, settings, control);
}

bool same_bits(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(glm::vec3)) == 0;
}

TEST(GroundTruth, TheImageIsTheSameBitForBitWithOneOrTwoWorkersAndOnEveryRun) {
  const GroundTruth one = busy_render(1), two = busy_render(2), again = busy_render(2);
  ASSERT_TRUE(one.complete && two.complete && again.complete);
  EXPECT_TRUE(same_bits(one.light, two.light)) << "1 against 2 workers";
  EXPECT_TRUE(same_bits(one.irradiance, two.irradiance)) << "1 against 2 workers";
  EXPECT_TRUE(same_bits(two.light, again.light)) << "two runs with 2 workers";
  EXPECT_EQ(one.rays, two.rays);
  // The scene is not trivially uniform: the jitter and the shadows do show.
  uint32_t distinct = 0;
  for (std::size_t i = 1; i < one.light.size(); ++i) distinct += one.light[i] != one.light[i - 1] ? 1 : 0;
  EXPECT_GT(distinct, one.light.size() / 2);
}

TEST(GroundTruth, ACancelledRunReportsItselfIncompleteAndWritesNothing) {
  std::atomic<bool> cancel{true};
  ProgressBar progress("cancelled", 1, false);
  RunControl control;
  control.cancel = &cancel;
  control.progress = &progress;
  const GroundTruth gt = busy_render(2, control);
  EXPECT_FALSE(gt.complete);
  EXPECT_EQ(progress.done(), 0u) << "no tile should run once cancelled";
  const std::string stem = (std::filesystem::temp_directory_path() / "halogen_bake_cancelled").string();
  std::filesystem::remove(stem + ".exr");
  EXPECT_THROW(write_ground_truth(gt, stem), Error);
  EXPECT_FALSE(std::filesystem::exists(stem + ".exr"));
  EXPECT_FALSE(std::filesystem::exists(stem + ".png"));
}

TEST(GroundTruth, WritesTheLinearExrAndTheDisplayPng) {
  const GroundTruth gt = busy_render(2);
  const std::string stem = (std::filesystem::temp_directory_path() / "halogen_bake_written").string();
  write_ground_truth(gt, stem);
  const render::HostImage exr = render::read_image(stem + ".exr", render::PixelType::f32);
  const render::HostImage png = render::read_image(stem + ".png");
  ASSERT_EQ(exr.width, gt.width);
  ASSERT_EQ(png.height, gt.height);
  const auto* f = reinterpret_cast<const float*>(exr.pixels.data());
  EXPECT_EQ(f[0], gt.light[0].r);
  EXPECT_EQ(std::to_integer<int>(png.pixels[0]), linear_to_srgb8(gt.light[0].r));
  EXPECT_FALSE(std::filesystem::exists(stem + ".partial.exr"));
}

TEST(GroundTruth, AnEmptySceneShowsTheSkyOrTheBackground) {
  render::SceneAsset asset;
  render::FrameDescription frame;
  frame.view = look_at({0.0f, 1.0f, 0.0f}, {0.0f, 1.0f, -1.0f}, 1.0f);
  frame.background = {0.1f, 0.2f, 0.3f};
  const TraceScene scene(asset, {});
  EXPECT_EQ(scene.triangle_count(), 0u);
  jobs::JobScheduler jobs(workers(2));
  GroundTruthSettings settings;
  settings.width = settings.height = 16;
  const GroundTruth flat = render_ground_truth(jobs, scene, frame, settings);
  for (const glm::vec3& c : flat.light) EXPECT_EQ(c, frame.background);
  frame.sky.enabled = true;
  const GroundTruth sky = render_ground_truth(jobs, scene, frame, settings);
  // Looking at the horizon: the top rows lean towards the zenith, the bottom ones to the ground.
  EXPECT_GT(sky.light[0].b, sky.light[15 * 16].b);
}

TEST(GroundTruth, BadPartsAreNamedAndBrokenTrianglesAreNeverHit) {
  render::SceneAsset asset;
  render::add_plane(asset, 2.0f, glm::mat4(1.0f), render::add_material(asset, matte(glm::vec3(0.5f))));
  std::vector<render::DrawPart> parts = TraceScene::instance_parts(asset);
  parts[0].primitive = 7;
  try {
    TraceScene bad(asset, parts);
    ADD_FAILURE() << "a missing primitive was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("draw part 0: primitive 7 of 1"), std::string::npos) << e.what();
  }
  parts[0].primitive = 0;
  parts[0].material = 3;
  EXPECT_THROW(TraceScene(asset, parts), Error);

  // One triangle of the plane collapsed, the other's vertex at NaN: neither is hit, nothing throws.
  render::SceneAsset broken = asset;
  broken.vertices[broken.indices[1]].position = broken.vertices[broken.indices[0]].position;
  broken.vertices[broken.indices[2]].position = broken.vertices[broken.indices[0]].position;
  broken.vertices[broken.indices[5]].position.x = std::nanf("");
  std::vector<render::DrawPart> ok = TraceScene::instance_parts(broken);
  render::DrawPart inf = ok[0];
  inf.world[3][0] = INFINITY;
  ok.push_back(inf);
  const TraceScene scene(broken, ok);
  EXPECT_EQ(scene.warnings().size(), 1u);
  for (float x : {-0.5f, 0.0f, 0.5f})
    for (float z : {-0.5f, 0.0f, 0.5f})
      EXPECT_FALSE(scene.intersect({{x, 1.0f, z}, {0.0f, -1.0f, 0.0f}}, true)) << x << ", " << z;
  EXPECT_TRUE(TraceScene(asset, TraceScene::instance_parts(asset)).intersect({{0.1f, 1.0f, 0.2f}, {0.0f, -1.0f, 0.0f}}, true));
}

TEST(GroundTruth, CameraRaysSkipBackFacesButShadowRaysDoNot) {
  render::SceneAsset asset;
  render::add_plane(asset, 2.0f, glm::mat4(1.0f), render::add_material(asset, matte(glm::vec3(0.5f))));
  const TraceScene scene(asset, TraceScene::instance_parts(asset));
  const Ray from_below{{0.0f, -1.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
  EXPECT_FALSE(scene.intersect(from_below, true));
  EXPECT_TRUE(scene.intersect(from_below, false));
  EXPECT_TRUE(scene.occluded(from_below));
}

}  // namespace
}  // namespace halogen::bake
