// Transparents and particles lit by the level's probes (issue 22 on issue 21's IBL; labels
// `transparent`, `particles`, `ibl`): extraction gives a visible transparent object its IBL map
// (also when its opaque parts are lightmapped, which keep their lightmaps), and each lit particle
// emitter the probes' blend at its centre, evaluated at its quads' corners; the same for one and
// two workers. On the device the forward pass draws a pane from its own map (red probes against
// blue ones change its colour, the wall behind it keeps its own map), from the nine coefficients
// with RendererSettings::ibl_map false, and with the ambient term where it has no map.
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
#include "halogen/render/draw_tree.h"
#include "halogen/render/error.h"
#include "halogen/render/ibl.h"
#include "halogen/render/particles.h"
#include "halogen/render/procedural.h"
#include "halogen/render/transparent.h"
#include "halogen/spu_jobs/scheduler.h"
#include "halogen/testing/golden.h"
#include "halogen/testing/vulkan_test.h"
#include "ibl_test_helpers.h"

namespace halogen::render {
namespace {

using testing::VulkanTest;
using namespace ibl_test;

TEST(ParticleIbl, AConstantEnvironmentIsTheAmbientTermAtEveryCorner) {
  const glm::vec3 ambient(0.2f, 0.3f, 0.4f);
  const auto corners = particle_ibl_corners(sh_constant(ambient), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0));
  for (const glm::vec3& c : corners) {
    EXPECT_NEAR(c.r, ambient.r, 1e-5f);
    EXPECT_NEAR(c.g, ambient.g, 1e-5f);
    EXPECT_NEAR(c.b, ambient.b, 1e-5f);
  }
}

TEST(ParticleIbl, TheUpperCornersTakeTheSkyAndTheLowerOnesTheFloorsBounce) {
  Sh9 sh = sh_constant(glm::vec3(0.1f));
  sh_add_directional(sh, glm::vec3(0, 1, 0), glm::vec3(0.1f, 0.2f, 0.5f));   // a blue sky above
  sh_add_directional(sh, glm::vec3(0, -1, 0), glm::vec3(0.4f, 0.3f, 0.1f));  // a warm floor below
  const glm::vec3 right(1, 0, 0), up(0, 1, 0);
  const auto c = particle_ibl_corners(sh, right, up);
  // particle_corners' order: (-,-) (+,-) (-,+) (+,+); 2 and 3 are the upper corners.
  for (int upper : {2, 3})
    for (int lower : {0, 1}) {
      EXPECT_GT(c[upper].b, 1.5f * c[lower].b) << upper << " " << lower;
      EXPECT_GT(c[lower].r, 1.5f * c[upper].r) << upper << " " << lower;
    }
  // The corners' mean, the quad's centre, is the light's mean over every direction (none of
  // the corners here is clamped at zero, which a strong light's far side can be).
  const glm::vec3 mean = 0.25f * (c[0] + c[1] + c[2] + c[3]);
  const glm::vec3 constant = sh.c[0] * 0.282094792f;
  EXPECT_NEAR(mean.r, constant.r, 1e-4f);
  EXPECT_NEAR(mean.b, constant.b, 1e-4f);
}

// A lit wall and a pane of pale glass in front of its left half, seen straight on; no sun and no
// local light, so what the pane adds is its pre-baked light alone.
SceneAsset pane_scene() {
  SceneAsset s;
  add_box(s, {4.0f, 2.5f, 0.2f}, glm::translate(glm::mat4(1.0f), {0.0f, 1.5f, -2.0f}),
          add_material(s, matte(glm::vec3(0.7f, 0.7f, 0.7f))));
  MaterialAsset glass = matte(glm::vec3(0.85f));
  glass.base_color.a = 0.45f;
  glass.alpha_blend = true;
  add_box(s, {1.0f, 1.0f, 0.02f}, glm::translate(glm::mat4(1.0f), {-1.0f, 1.5f, 0.0f}), add_material(s, glass));
  return s;
}

constexpr uint32_t kW = 200, kH = 120;
const glm::vec3 kRed(1.2f, 0.1f, 0.1f), kBlue(0.1f, 0.1f, 1.2f), kGreen(0.1f, 0.5f, 0.1f);

// The frame with the pane lit by a constant environment of `pane` (none: the ambient term) and
// the wall by one of kGreen (both through their maps), as extraction would give them.
FrameDescription pane_frame(const SceneAsset& asset, const GpuScene& scene, const glm::vec3* pane) {
  FrameDescription f;
  f.view = make_view(glm::inverse(glm::lookAt(glm::vec3(0.0f, 1.5f, 4.0f), glm::vec3(0.0f, 1.5f, -2.0f), glm::vec3(0, 1, 0))),
                     0.9f, float(kW) / float(kH), 0.1f, 40.0f);
  scene.append_draws(asset, glm::mat4(1.0f), f.opaque);
  f.ambient = glm::vec3(0.3f);
  move_transparents(f, asset);
  if (pane) {
    for (const glm::vec3& c : {*pane, kGreen}) {
      f.ibl_sh.push_back(sh_rotate(sh_constant(c), glm::mat3(f.view.view)));
      f.ibl_maps.push_back(encode_ibl_map(f.ibl_sh.back()));
    }
    for (TransparentPart& t : f.transparent) t.part.ibl = 0;
    for (DrawPart& p : f.opaque) p.ibl = 1;
  }
  return f;
}

TEST_F(VulkanTest, AGlassPaneUnderRedProbesIsRedderThanUnderBlueOnesAndMatchesGolden) {
  Fixture fx(context(), kW, kH);
  const SceneAsset asset = pane_scene();
  const auto scene = fx.renderer.upload(asset);
  HostImage image[3];  // the ambient term, red probes, blue probes
  const glm::vec3* env[3] = {nullptr, &kRed, &kBlue};
  for (int i = 0; i < 3; ++i) {
    const FrameDescription f = pane_frame(asset, *scene, env[i]);
    ASSERT_EQ(f.transparent.size(), 1u);
    const FrameStats stats = fx.renderer.render(f, *scene);
    EXPECT_EQ(stats.transparent_draws, 1u);
    EXPECT_EQ(stats.pass("ibl_upload")->recorded, i > 0);
    image[i] = fx.renderer.read_output();
  }
  const uint32_t gx = kW / 2 - 40, gy = kH / 2, wx = kW / 2 + 50;  // on the pane; on the wall beside it
  const glm::vec3 ambient = pixel(image[0], gx, gy), red = pixel(image[1], gx, gy), blue = pixel(image[2], gx, gy);
  EXPECT_NEAR(ambient.r, ambient.b, 2.0f / 255.0f) << "the ambient term is grey";
  EXPECT_GT(red.r, red.b + 0.15f) << red.r << " " << red.b;
  EXPECT_GT(blue.b, blue.r + 0.15f) << blue.r << " " << blue.b;
  // The wall keeps its own (green) map in both: the pane reads its draw's map, not the wall's.
  EXPECT_EQ(pixel(image[1], wx, gy), pixel(image[2], wx, gy));
  EXPECT_GT(pixel(image[1], wx, gy).g, pixel(image[1], wx, gy).r + 0.1f);
  const auto r = testing::check_golden("transparent_glass_ibl_red", image[1]);
  EXPECT_TRUE(r.passed) << r.message;

  // The nine coefficients per pixel: no atlas, the same light within the map's error.
  fx.renderer.settings().ibl_map = false;
  const FrameStats sh_stats = fx.renderer.render(pane_frame(asset, *scene, &kRed), *scene);
  EXPECT_EQ(sh_stats.pass("ibl_upload")->culled, "no work: IBL from SH coefficients: no atlas");
  const glm::vec3 sh_red = pixel(fx.renderer.read_output(), gx, gy);
  EXPECT_NEAR(sh_red.r, red.r, 4.0f / 255.0f);
  EXPECT_NEAR(sh_red.b, red.b, 4.0f / 255.0f);

  // A transparent part naming a map the frame lacks is refused before anything is recorded.
  FrameDescription bad = pane_frame(asset, *scene, &kRed);
  bad.transparent[0].part.ibl = 2;
  try {
    fx.renderer.render(bad, *scene);
    ADD_FAILURE() << "a transparent part naming IBL map 2 of 2 was drawn";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("transparent part"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace halogen::render

namespace halogen::gameplay {
namespace {

// Probes lighting x < 0 red and x > 0 blue, a glass pane (its own object), a crate with a glass
// window (one object, an opaque and a transparent part, lightmapped) and a smoke emitter.
struct ProbeLevel {
  render::SceneAsset asset;
  std::vector<render::DrawTree> trees;
  ecs::Registry registry;
  ecs::Entity pane, crate, smoke;

  ProbeLevel() {
    render::MaterialAsset grey;
    grey.base_color = glm::vec4(0.6f, 0.6f, 0.6f, 1.0f);
    render::MaterialAsset glass = grey;
    glass.base_color.a = 0.4f;
    glass.alpha_blend = true;
    const uint32_t opaque = render::add_material(asset, grey), clear = render::add_material(asset, glass);
    const uint32_t pane_mesh = render::add_box(asset, {0.6f, 0.6f, 0.02f}, glm::mat4(1.0f), clear);
    const uint32_t crate_mesh = render::add_box(asset, glm::vec3(0.4f), glm::mat4(1.0f), opaque);
    const uint32_t window = render::add_box(asset, {0.3f, 0.3f, 0.02f}, glm::translate(glm::mat4(1.0f), {0, 0, 0.42f}), clear);
    asset.meshes[crate_mesh].primitives.push_back(asset.meshes[window].primitives[0]);  // one object, two parts
    trees.push_back(render::single_mesh_tree(asset, pane_mesh));
    trees.push_back(render::single_mesh_tree(asset, crate_mesh));
    asset.instances.clear();
    for (int x = -6; x <= 6; ++x)
      for (int z = -2; z <= 2; z += 2) {
        if (x == 0) continue;
        ProbeComponent p;
        p.position = glm::dvec3(x, 1.0, z);
        p.radius = 3.0f;
        p.baked = true;
        p.sh = render::sh_constant(x < 0 ? glm::vec3(0.8f, 0.1f, 0.1f) : glm::vec3(0.1f, 0.1f, 0.8f)).c;
        registry.emplace<ProbeComponent>(registry.create(), p);
      }
    pane = object(0, {-3.0, 1.0, 0.0});
    crate = object(1, {3.0, 1.0, 0.0});
    registry.write<MeshRenderer>(crate).lightmaps = 0;
    ParticleEmitterSettings s;
    s.rate = 60.0f;
    s.burst = 20;
    s.lifetime = 1.5f;
    s.velocity = glm::vec3(0.0f, 0.8f, 0.0f);
    s.spread = 0.5f;
    s.size_start = 0.3f;
    s.size_end = 0.6f;
    s.color_start = glm::vec4(0.6f, 0.6f, 0.6f, 0.6f);
    s.color_end = glm::vec4(0.5f, 0.5f, 0.5f, 0.0f);
    s.seed = 5;
    smoke = registry.create();
    registry.emplace<Transform>(smoke, Transform{glm::dvec3(-3.0, 0.5, 1.0)});
    registry.emplace<WorldTransform>(smoke);
    ParticleEmitterComponent c;
    c.settings = s;
    registry.emplace<ParticleEmitterComponent>(smoke, c);
    settle();
  }
  // Placed, and not moving (a lightmapped object that moved takes the IBL instead).
  void settle() {
    update_world_transforms(registry);
    std::vector<ecs::Entity> placed;
    registry.view<const WorldTransform>().each([&](ecs::Entity e, const WorldTransform&) { placed.push_back(e); });
    for (ecs::Entity e : placed) {
      WorldTransform& w = registry.write<WorldTransform>(e);
      w.prev_world = w.world;
    }
  }
  ecs::Entity object(uint32_t tree, glm::dvec3 at) {
    const ecs::Entity e = registry.create();
    registry.emplace<Transform>(e, Transform{at});
    registry.emplace<WorldTransform>(e);
    registry.emplace<MeshRenderer>(e, MeshRenderer{tree});
    return e;
  }
  void move(ecs::Entity e, glm::dvec3 to) {
    registry.write<Transform>(e).position = to;
    settle();
  }
};

struct Extracted {
  render::FrameDescription frame;
  ExtractionStats stats;
};

// `ticks` of the particle system, then one frame, on `workers` threads; `probes` false removes
// them first (the ambient term alone).
Extracted run(ProbeLevel& level, uint32_t workers, int ticks, bool probes = true) {
  if (!probes) {
    std::vector<ecs::Entity> gone;
    level.registry.view<const ProbeComponent>().each([&](ecs::Entity e, const ProbeComponent&) { gone.push_back(e); });
    for (ecs::Entity e : gone) level.registry.destroy(e);
  }
  jobs::SchedulerConfig config;
  config.threads = workers;
  jobs::JobScheduler scheduler(config);
  FrameExtractor extractor;
  extractor.set_ambient(glm::vec3(0.05f));
  extractor.set_lightmaps({{LightmapBinding{level.trees[1].parts[0].primitive, 0}}});
  ParticleSystem system;
  CameraView c;
  c.world = glm::inverse(glm::lookAt(glm::dvec3(0.0, 2.0, 9.0), glm::dvec3(0.0, 1.0, 0.0), glm::dvec3(0, 1, 0)));
  c.aspect = 16.0f / 9.0f;
  c.zfar = 60.0f;
  Extracted out;
  out.frame.ambient = glm::vec3(0.05f);
  const jobs::JobStatus status = scheduler.run_main([&] {
    for (int t = 0; t < ticks; ++t) system.update(scheduler, level.registry, 1.0f / 60.0f);
    extractor.extract(scheduler, level.registry, level.trees, c, out.frame, out.stats);
  });
  EXPECT_TRUE(status.ok()) << status.message;
  return out;
}

glm::vec3 towards_camera(const render::FrameDescription& f, int32_t map) {
  return render::sh_cosine_mean(f.ibl_sh.at(std::size_t(map)), glm::vec3(0, 0, 1));
}

// The premultiplied light of a particle vertex over its coverage.
glm::vec3 vertex_light(const render::ParticleVertex& v) {
  const glm::vec4 c(glm::unpackHalf2x16(v.color[0]), glm::unpackHalf2x16(v.color[1]));
  return c.a > 0.02f ? glm::vec3(c) / c.a : glm::vec3(-1.0f);
}

// The map of the transparent part drawing `primitive`.
int32_t map_of(const render::FrameDescription& f, uint32_t primitive) {
  for (const render::TransparentPart& t : f.transparent)
    if (t.part.primitive == primitive) return t.part.ibl;
  ADD_FAILURE() << "no transparent part draws primitive " << primitive;
  return render::kNoIbl;
}

TEST(TransparentIbl, AGlassPaneTakesTheMapOfTheProbesAroundIt) {
  ProbeLevel level;
  const uint32_t pane = level.trees[0].parts[0].primitive;
  const Extracted red = run(level, 2, 0);
  ASSERT_EQ(red.frame.transparent.size(), 2u);  // the pane and the crate's window
  for (const render::TransparentPart& t : red.frame.transparent) EXPECT_NE(t.part.ibl, render::kNoIbl);
  ASSERT_NE(map_of(red.frame, pane), render::kNoIbl);
  const glm::vec3 in_red = towards_camera(red.frame, map_of(red.frame, pane));
  EXPECT_GT(in_red.r, 3.0f * in_red.b) << in_red.r << " " << in_red.b;
  level.move(level.pane, {1.5, 1.0, 0.0});  // into the blue probes
  const Extracted blue = run(level, 2, 0);
  ASSERT_NE(map_of(blue.frame, pane), render::kNoIbl);
  const glm::vec3 in_blue = towards_camera(blue.frame, map_of(blue.frame, pane));
  EXPECT_GT(in_blue.b, 3.0f * in_blue.r) << in_blue.r << " " << in_blue.b;
}

TEST(TransparentIbl, ALightmappedObjectsGlassTakesAMapWhileItsOpaquePartKeepsItsLightmap) {
  ProbeLevel level;
  const Extracted e = run(level, 2, 0);
  EXPECT_EQ(e.stats.ibl_objects, 2u);  // the pane and the crate (for its window)
  const render::DrawPart* crate = nullptr;
  for (const render::DrawPart& p : e.frame.opaque)
    if (p.primitive == level.trees[1].parts[0].primitive) crate = &p;
  ASSERT_NE(crate, nullptr);
  EXPECT_EQ(crate->lightmap, 0);
  EXPECT_EQ(crate->ibl, render::kNoIbl);
  bool window = false;
  for (const render::TransparentPart& t : e.frame.transparent)
    if (t.part.primitive == level.trees[1].parts[1].primitive) {
      window = true;
      EXPECT_NE(t.part.ibl, render::kNoIbl);
      const glm::vec3 c = towards_camera(e.frame, t.part.ibl);
      EXPECT_GT(c.b, 3.0f * c.r) << "the crate stands in the blue probes";
    }
  EXPECT_TRUE(window);
}

TEST(ParticleIbl, SmokeInRedProbesIsRedderThanInBlueAndWithoutProbesItTakesTheAmbientTerm) {
  ProbeLevel red_level, blue_level, bare_level;
  blue_level.move(blue_level.smoke, {3.0, 0.5, 1.0});
  const Extracted red = run(red_level, 2, 30), blue = run(blue_level, 2, 30), bare = run(bare_level, 2, 30, false);
  ASSERT_EQ(red.frame.particles.size(), 1u);
  ASSERT_EQ(red.frame.particle_vertices.size(), blue.frame.particle_vertices.size());
  ASSERT_EQ(red.frame.particle_vertices.size(), bare.frame.particle_vertices.size());
  EXPECT_EQ(bare.stats.probes, 0u);
  int counted = 0;
  for (std::size_t v = 0; v < red.frame.particle_vertices.size(); ++v) {
    const glm::vec3 r = vertex_light(red.frame.particle_vertices[v]), b = vertex_light(blue.frame.particle_vertices[v]),
                    a = vertex_light(bare.frame.particle_vertices[v]);
    if (r.r < 0.0f || b.r < 0.0f || a.r < 0.0f) continue;  // too faint to divide by its coverage
    ++counted;
    EXPECT_GT(r.r, 2.0f * r.b) << v;
    EXPECT_GT(b.b, 2.0f * b.r) << v;
    EXPECT_NEAR(a.r, a.b, 0.02f * a.r) << v << ": the ambient term is grey";
  }
  EXPECT_GT(counted, 40);
}

TEST(TransparentIbl, MapsAndParticleVerticesAreTheSameForOneAndTwoWorkers) {
  ProbeLevel one, two;
  const Extracted a = run(one, 1, 30), b = run(two, 2, 30);
  ASSERT_EQ(a.frame.ibl_maps.size(), b.frame.ibl_maps.size());
  ASSERT_EQ(a.frame.transparent.size(), b.frame.transparent.size());
  for (std::size_t i = 0; i < a.frame.ibl_maps.size(); ++i) EXPECT_EQ(a.frame.ibl_maps[i], b.frame.ibl_maps[i]) << i;
  for (std::size_t i = 0; i < a.frame.transparent.size(); ++i)
    EXPECT_EQ(a.frame.transparent[i].part.ibl, b.frame.transparent[i].part.ibl) << i;
  ASSERT_EQ(a.frame.particle_vertices.size(), b.frame.particle_vertices.size());
  ASSERT_GT(a.frame.particle_vertices.size(), 0u);
  EXPECT_EQ(std::memcmp(a.frame.particle_vertices.data(), b.frame.particle_vertices.data(),
                        a.frame.particle_vertices.size() * sizeof(render::ParticleVertex)),
            0);
}

}  // namespace
}  // namespace halogen::gameplay
