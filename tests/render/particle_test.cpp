// Particles drawn (label `particles`): the per-vertex light, the atlas and the quads on the CPU;
// extraction's batches (back to front, an alpha emitter's particles back to front within it,
// culling, the display between ticks, the same vertices for 1 and 4 workers); on the device, an
// emitter at a fixed seed at three times (goldens), the half and quarter resolution paths within
// a FLIP bound of full resolution, and no pass for a frame without particles.
#include <cstring>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/packing.hpp>
#include <gtest/gtest.h>

#include "halogen/ecs/registry.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/extraction.h"
#include "halogen/gameplay/particles.h"
#include "halogen/gameplay/transform_system.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/error.h"
#include "halogen/render/image_error.h"
#include "halogen/render/particles.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/testing/golden.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::gameplay {
namespace {

using render::LocalLight;
using render::ParticleVertex;
using testing::VulkanTest;

constexpr float kTick = 1.0f / 60.0f;
constexpr uint32_t kW = 320, kH = 180;

glm::vec4 color_of(const ParticleVertex& v) {
  return glm::vec4(glm::unpackHalf2x16(v.color[0]), glm::unpackHalf2x16(v.color[1]));
}

TEST(ParticleLight, APointLightAddsItsAttenuatedColourAndASpotNothingOutsideItsCone) {
  LocalLight point;
  point.position = glm::vec3(0.0f, 2.0f, 0.0f);
  point.radius = 4.0f;
  point.color = glm::vec3(1.0f, 0.5f, 0.25f);
  point.intensity = 2.0f;
  const glm::vec3 base(0.1f);
  const std::array<uint32_t, 4> picked = {0, render::kNoLight, render::kNoLight, render::kNoLight};
  // 2 m below the light: (1 - (2/4)^2)^2 = 0.5625 of its colour x intensity.
  const glm::vec3 lit = render::particle_light(std::span(&point, 1), picked, base, glm::vec3(0.0f));
  const glm::vec3 expected = base + point.color * point.intensity * 0.5625f;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(lit[c], expected[c], 1e-5f) << c;
  // Beyond its radius, and with no light picked: the base alone.
  EXPECT_EQ(render::particle_light(std::span(&point, 1), picked, base, glm::vec3(0.0f, -3.0f, 0.0f)), base);
  const std::array<uint32_t, 4> none = {render::kNoLight, render::kNoLight, render::kNoLight, render::kNoLight};
  EXPECT_EQ(render::particle_light(std::span(&point, 1), none, base, glm::vec3(0.0f)), base);
  LocalLight spot = point;
  spot.type = render::LocalLightType::spot;
  spot.direction = glm::vec3(1.0f, 0.0f, 0.0f);  // sideways: the point below is outside its cone
  spot.inner_angle = 0.2f;
  spot.outer_angle = 0.3f;
  EXPECT_EQ(render::particle_light(std::span(&spot, 1), picked, base, glm::vec3(0.0f)), base);
  spot.direction = glm::vec3(0.0f, -1.0f, 0.0f);  // straight at it: the full value
  const glm::vec3 aimed = render::particle_light(std::span(&spot, 1), picked, base, glm::vec3(0.0f));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(aimed[c], expected[c], 1e-5f) << c;
}

TEST(ParticleAtlas, EveryFrameIsCoveredAtItsCentreAndEmptyOnItsBorderTheSameEveryTime) {
  const render::HostImage a = render::make_particle_atlas(), b = render::make_particle_atlas();
  ASSERT_EQ(a.width, render::kParticleSprites * render::kParticleSpriteSize);
  ASSERT_EQ(a.height, render::kParticleSpriteSize);
  EXPECT_EQ(a.pixels, b.pixels);
  auto alpha = [&](uint32_t x, uint32_t y) { return std::to_integer<int>(a.pixels[(std::size_t(y) * a.width + x) * 4 + 3]); };
  const uint32_t s = render::kParticleSpriteSize;
  for (uint32_t f = 0; f < render::kParticleSprites; ++f) {
    EXPECT_GT(alpha(f * s + s / 2, s / 2), 100) << "frame " << f;
    for (uint32_t i = 0; i < s; ++i) {
      EXPECT_EQ(alpha(f * s + i, 0), 0) << f;
      EXPECT_EQ(alpha(f * s + i, s - 1), 0) << f;
      EXPECT_EQ(alpha(f * s, i), 0) << f;
      EXPECT_EQ(alpha(f * s + s - 1, i), 0) << f;
    }
  }
}

TEST(ParticleQuad, TheCornersSpanTheViewPlaneAroundTheCentreWithTheirFramesUv) {
  std::array<ParticleVertex, 4> q;
  const std::array<glm::vec4, 4> colors = {glm::vec4(0.25f), glm::vec4(0.5f), glm::vec4(1.0f), glm::vec4(2.0f, 1.0f, 0.5f, 0.0f)};
  render::write_particle_quad(q.data(), glm::vec3(1.0f, 2.0f, 3.0f), 0.5f, glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), 2, colors);
  EXPECT_EQ(q[0].position, glm::vec3(0.75f, 1.75f, 3.0f));
  EXPECT_EQ(q[3].position, glm::vec3(1.25f, 2.25f, 3.0f));
  auto near = [](glm::vec2 a, glm::vec2 b) { return glm::length(a - b) < 1e-4f; };
  EXPECT_TRUE(near(glm::unpackUnorm2x16(q[0].uv), glm::vec2(0.5f, 1.0f)));  // frame 2 of 4, bottom left
  EXPECT_TRUE(near(glm::unpackUnorm2x16(q[3].uv), glm::vec2(0.75f, 0.0f)));
  for (int k = 0; k < 4; ++k) EXPECT_EQ(color_of(q[k]), colors[k]) << k;
  std::vector<uint32_t> indices;
  render::append_particle_indices(indices, 1, 2);
  EXPECT_EQ(indices, (std::vector<uint32_t>{4, 5, 6, 6, 5, 7, 8, 9, 10, 10, 9, 11}));
}

// A level of emitters: smoke rising in front of the camera, sparks beside it, and one behind the
// camera; a point light by the smoke.
struct EmitterLevel {
  ecs::Registry registry;
  ecs::Entity smoke, sparks, behind;

  EmitterLevel() {
    ParticleEmitterSettings s;
    s.rate = 60.0f;
    s.burst = 20;
    s.lifetime = 1.5f;
    s.lifetime_jitter = 0.3f;
    s.velocity = glm::vec3(0.0f, 1.2f, 0.0f);
    s.spread = 0.5f;
    s.gravity = glm::vec3(0.0f, 0.3f, 0.0f);
    s.drag = 0.4f;
    s.size_start = 0.25f;
    s.size_end = 0.8f;
    s.color_start = glm::vec4(0.5f, 0.5f, 0.55f, 0.6f);
    s.color_end = glm::vec4(0.4f, 0.4f, 0.45f, 0.0f);
    s.sprite = render::ParticleSprite::smoke;
    s.seed = 7;
    smoke = emitter(s, {-0.6f, 0.2f, -1.0f});
    ParticleEmitterSettings k;
    k.rate = 90.0f;
    k.lifetime = 0.6f;
    k.velocity = glm::vec3(0.0f, 3.0f, 0.0f);
    k.spread = 0.9f;
    k.speed_jitter = 0.5f;
    k.size_start = 0.08f;
    k.size_end = 0.03f;
    k.color_start = glm::vec4(4.0f, 2.2f, 0.8f, 1.0f);
    k.color_end = glm::vec4(2.0f, 0.6f, 0.1f, 1.0f);
    k.blend = ParticleBlend::additive;
    k.sprite = render::ParticleSprite::spark;
    k.lit = false;
    k.seed = 11;
    sparks = emitter(k, {0.9f, 0.1f, -1.5f});
    behind = emitter(s, {0.0f, 1.0f, 8.0f});
    const ecs::Entity light = registry.create();
    registry.emplace<Transform>(light, Transform{glm::dvec3(-0.2, 1.2, -0.4)});
    registry.emplace<WorldTransform>(light);
    LightComponent l;
    l.light.radius = 3.0f;
    l.light.intensity = 2.0f;
    l.light.color = glm::vec3(1.0f, 0.7f, 0.4f);
    registry.emplace<LightComponent>(light, l);
    update_world_transforms(registry);
  }
  ecs::Entity emitter(const ParticleEmitterSettings& s, glm::vec3 at) {
    const ecs::Entity e = registry.create();
    registry.emplace<Transform>(e, Transform{glm::dvec3(at)});
    registry.emplace<WorldTransform>(e);
    ParticleEmitterComponent c;
    c.settings = s;
    registry.emplace<ParticleEmitterComponent>(e, c);
    return e;
  }
};

CameraView camera(float tick_alpha = 1.0f) {
  CameraView c;
  c.world = glm::inverse(glm::lookAt(glm::vec3(0.0f, 1.0f, 3.0f), glm::vec3(0.0f, 0.8f, -1.0f), glm::vec3(0, 1, 0)));
  c.aspect = float(kW) / float(kH);
  c.yfov = 0.9f;
  c.znear = 0.1f;
  c.zfar = 60.0f;
  c.tick_alpha = tick_alpha;
  return c;
}

// Simulates `ticks` ticks and extracts one frame, on `workers` threads.
render::FrameDescription simulate_and_extract(EmitterLevel& level, uint32_t workers, int ticks,
                                              ExtractionStats& stats, float tick_alpha = 1.0f) {
  jobs::SchedulerConfig config;
  config.threads = workers;
  jobs::JobScheduler scheduler(config);
  ParticleSystem system;
  FrameExtractor extractor;
  render::FrameDescription frame;
  const jobs::JobStatus status = scheduler.run_main([&] {
    for (int t = 0; t < ticks; ++t) system.update(scheduler, level.registry, kTick);
    extractor.extract(scheduler, level.registry, {}, camera(tick_alpha), frame, stats);
  });
  EXPECT_TRUE(status.ok()) << status.message;
  return frame;
}

float view_depth(const render::FrameDescription& f, const ParticleVertex* quad) {
  glm::vec3 centre(0.0f);
  for (int k = 0; k < 4; ++k) centre += 0.25f * quad[k].position;
  return -(f.view.view * glm::vec4(centre, 1.0f)).z;
}

TEST(ParticleExtraction, BatchesGoBackToFrontAnAlphaEmittersParticlesTooAndOneOutOfViewIsCulled) {
  EmitterLevel level;
  ExtractionStats stats;
  const render::FrameDescription f = simulate_and_extract(level, 2, 30, stats);
  ASSERT_EQ(f.particles.size(), 2u);
  EXPECT_EQ(stats.particle_emitters, 2u);
  EXPECT_EQ(stats.particle_emitters_culled, 1u);  // the one behind the camera
  const auto& smoke = level.registry.get<ParticleEmitterComponent>(level.smoke);
  const auto& sparks = level.registry.get<ParticleEmitterComponent>(level.sparks);
  EXPECT_EQ(stats.particles, smoke.particles.size() + sparks.particles.size());
  EXPECT_EQ(f.particle_vertices.size(), 4u * stats.particles);
  EXPECT_GE(f.particles[0].view_depth, f.particles[1].view_depth);
  // The sparks (1.5 m away) are behind the smoke (1 m): drawn first.
  EXPECT_EQ(f.particles[0].quad_count, sparks.particles.size());
  EXPECT_EQ(f.particles[1].quad_count, smoke.particles.size());
  // Within the smoke, back to front; the sparks add light and hide nothing (coverage 0).
  const render::ParticleBatch& s = f.particles[1];
  for (uint32_t q = s.first_quad + 1; q < s.first_quad + s.quad_count; ++q)
    EXPECT_GE(view_depth(f, &f.particle_vertices[4 * (q - 1)]) + 1e-4f, view_depth(f, &f.particle_vertices[4 * q])) << q;
  const render::ParticleBatch& k = f.particles[0];
  for (uint32_t v = 4 * k.first_quad; v < 4 * (k.first_quad + k.quad_count); ++v) {
    EXPECT_EQ(color_of(f.particle_vertices[v]).a, 0.0f);
    EXPECT_GT(color_of(f.particle_vertices[v]).r, 0.0f);
  }
}

TEST(ParticleExtraction, LitCornersNearerTheLightAreBrighterAndUnlitSparksKeepTheirColour) {
  EmitterLevel level;
  ExtractionStats stats;
  const render::FrameDescription f = simulate_and_extract(level, 1, 30, stats);
  ASSERT_EQ(f.lights.size(), 1u);
  const render::ParticleBatch& s = f.particles[1];
  // Of the smoke's corners, the one nearest the light over its coverage is brighter than the
  // farthest one.
  float near_d = 1e9f, far_d = -1.0f, near_l = 0.0f, far_l = 0.0f;
  for (uint32_t v = 4 * s.first_quad; v < 4 * (s.first_quad + s.quad_count); ++v) {
    const glm::vec4 c = color_of(f.particle_vertices[v]);
    if (c.a < 0.05f) continue;
    const float d = glm::length(f.particle_vertices[v].position - f.lights[0].position);
    const float l = c.r / c.a;
    if (d < near_d) near_d = d, near_l = l;
    if (d > far_d) far_d = d, far_l = l;
  }
  EXPECT_GT(near_l, far_l * 1.2f) << near_d << " " << far_d;
}

TEST(ParticleExtraction, BetweenTicksAParticleIsShownPartWayAlongItsLastStep) {
  EmitterLevel level;
  ExtractionStats stats;
  const render::FrameDescription latest = simulate_and_extract(level, 1, 20, stats, 1.0f);
  EmitterLevel again;
  const render::FrameDescription before = simulate_and_extract(again, 1, 20, stats, 0.0f);
  ASSERT_EQ(latest.particle_vertices.size(), before.particle_vertices.size());
  const auto& smoke = level.registry.get<ParticleEmitterComponent>(level.smoke);
  // The smoke's oldest particle: at alpha 0 it is one tick's velocity behind where alpha 1 shows it.
  const render::ParticleBatch& b = latest.particles[1];
  const glm::vec3 step = smoke.particles.front().velocity * kTick;
  bool found = false;
  for (uint32_t q = b.first_quad; q < b.first_quad + b.quad_count && !found; ++q) {
    const glm::vec3 d = latest.particle_vertices[4 * q].position - before.particle_vertices[4 * q].position;
    if (glm::length(d - step) < 1e-4f) found = true;
  }
  EXPECT_TRUE(found) << "no quad moved by the oldest particle's last step";
}

TEST(ParticleExtraction, TheVerticesAreTheSameForOneAndFourWorkers) {
  EmitterLevel one, four;
  ExtractionStats s1, s4;
  const render::FrameDescription a = simulate_and_extract(one, 1, 45, s1);
  const render::FrameDescription b = simulate_and_extract(four, 4, 45, s4);
  ASSERT_EQ(a.particle_vertices.size(), b.particle_vertices.size());
  ASSERT_GT(a.particle_vertices.size(), 0u);
  EXPECT_EQ(std::memcmp(a.particle_vertices.data(), b.particle_vertices.data(),
                        a.particle_vertices.size() * sizeof(ParticleVertex)),
            0);
  ASSERT_EQ(a.particles.size(), b.particles.size());
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    EXPECT_EQ(a.particles[i].first_quad, b.particles[i].first_quad);
    EXPECT_EQ(a.particles[i].quad_count, b.particles[i].quad_count);
  }
}

TEST(ParticleExtraction, BadDrawSettingsAreRefusedNamingTheField) {
  ParticleEmitterSettings s;
  s.sprite = render::ParticleSprite::spark;
  s.sprite_frames = 3;  // frames 2..4 of 4
  EXPECT_THROW(validate_emitter(s, "test"), std::invalid_argument);
  s.sprite_frames = 2;
  EXPECT_NO_THROW(validate_emitter(s, "test"));
  s.softness = NAN;
  try {
    validate_emitter(s, "test emitter");
    FAIL() << "a NaN softness was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("test emitter: softness"), std::string::npos) << e.what();
  }
}

// The device: the emitters over a floor and in front of a wall.
struct Stage {
  render::SceneAsset asset;
  render::PipelineCache cache;
  render::DeferredRenderer renderer;
  std::shared_ptr<const render::GpuScene> scene;
  explicit Stage(const render::Context& ctx) : cache(ctx, ""), renderer(ctx, cache, {kW, kH}) {
    render::MaterialAsset m;
    m.base_color = glm::vec4(0.45f, 0.42f, 0.4f, 1.0f);
    m.roughness = 0.8f;
    const uint32_t mat = render::add_material(asset, m);
    render::add_plane(asset, 20.0f, glm::mat4(1.0f), mat);
    render::add_box(asset, {4.0f, 2.5f, 0.2f}, glm::translate(glm::mat4(1.0f), {0.0f, 2.5f, -3.0f}), mat);
    scene = renderer.upload(asset);
  }
  render::HostImage render(render::FrameDescription f, uint32_t resolution, render::FrameStats* stats = nullptr) {
    // Extraction's frame is camera-relative: the stage goes where its origin says.
    scene->append_draws(asset, glm::translate(glm::mat4(1.0f), -glm::vec3(f.origin)), f.opaque);
    renderer.settings().particle_resolution = resolution;
    const render::FrameStats s = renderer.render(f, *scene);
    if (stats) *stats = s;
    return renderer.read_output();
  }
};

TEST_F(VulkanTest, AnEmitterAtAFixedSeedMatchesItsGoldenAtThreeTimes) {
  Stage stage(context());
  EmitterLevel level;
  const int ticks[3] = {6, 30, 90};  // 0.1 s (the burst), 0.5 s, 1.5 s (its first particles dying)
  const char* goldens[3] = {"particles_t010", "particles_t050", "particles_t150"};
  int done = 0;
  for (int i = 0; i < 3; ++i) {
    ExtractionStats stats;
    render::FrameDescription f = simulate_and_extract(level, 2, ticks[i] - done, stats);
    done = ticks[i];
    render::FrameStats fs;
    const render::HostImage img = stage.render(f, 1, &fs);
    EXPECT_EQ(fs.particle_draws, 2u);
    EXPECT_EQ(fs.particle_quads, stats.particles);
    EXPECT_EQ(fs.particle_scale, 1u);
    const auto r = halogen::testing::check_golden(goldens[i], img);
    EXPECT_TRUE(r.passed) << r.message;
  }
}

TEST_F(VulkanTest, HalfAndQuarterResolutionParticlesStayWithinAFlipBoundOfFullResolution) {
  Stage stage(context());
  EmitterLevel level;
  ExtractionStats stats;
  const render::FrameDescription f = simulate_and_extract(level, 2, 40, stats);
  render::FrameDescription empty = f;
  empty.particles.clear();
  empty.particle_vertices.clear();
  const render::HostImage none = stage.render(empty, 1);
  const render::HostImage full = stage.render(f, 1);
  const double visible = render::flip(none, full).mean;
  EXPECT_GT(visible, 0.01) << "the particles barely show";
  for (uint32_t scale : {2u, 4u}) {
    render::FrameStats fs;
    const render::HostImage low = stage.render(f, scale, &fs);
    EXPECT_EQ(fs.particle_scale, scale);
    for (const char* pass : {"particle_depth", "particles", "particle_composite"}) {
      const render::PassStats* p = fs.pass(pass);
      ASSERT_NE(p, nullptr) << pass;
      EXPECT_TRUE(p->recorded) << pass << ": " << p->culled;
    }
    const double error = render::flip(full, low).mean;
    // Lower resolution loses the sparks' fine detail, not the particles: well under what they add.
    EXPECT_LT(error, 0.5 * visible) << "1/" << scale << ": " << error << " against the particles' " << visible;
    // Measured 0.0057 at half and 0.0118 at quarter size (lavapipe).
    EXPECT_LT(error, scale == 2 ? 0.01 : 0.02) << "1/" << scale;
  }
}

TEST_F(VulkanTest, AFrameWithoutParticlesRecordsNoParticlePassAndBadSettingsAreRefused) {
  Stage stage(context());
  render::FrameStats fs;
  stage.render(render::FrameDescription{}, 4, &fs);
  const render::PassStats* p = fs.pass("particles");
  ASSERT_NE(p, nullptr);
  EXPECT_FALSE(p->recorded);
  EXPECT_EQ(p->culled, "no work: no particles");
  EXPECT_EQ(fs.pass("particle_composite"), nullptr);
  EXPECT_EQ(fs.particle_scale, 0u);
  try {
    stage.render(render::FrameDescription{}, 3);
    FAIL() << "particle_resolution 3 was accepted";
  } catch (const render::Error& e) {
    EXPECT_NE(std::string(e.what()).find("particle_resolution is 3"), std::string::npos) << e.what();
  }
  render::FrameDescription bad;
  bad.particle_vertices.resize(8);
  bad.particles.push_back({1, 2, 1.0f, 0.1f});  // quads 1..3 of 2
  EXPECT_THROW(stage.render(bad, 1), render::Error);
  stage.render(render::FrameDescription{}, 1);  // and the renderer goes on
}

}  // namespace
}  // namespace halogen::gameplay
