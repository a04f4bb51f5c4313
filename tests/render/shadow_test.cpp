// Spot-light shadows: the shadow map pass between query and shading, PCF, bias defaults, the
// fade by size, and conditional rendering skipping the shadow work of a hidden light.
#include <cstdio>
#include <memory>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/render/deferred_renderer.h"
#include "halogen/render/image_error.h"
#include "halogen/render/light_volumes.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/testing/golden.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::render {
namespace {

using testing::VulkanTest;

constexpr uint32_t kW = 320, kH = 180;

struct ShadowScene {
  SceneAsset asset;
  uint32_t box_mesh = 0;
  ShadowScene(bool wall) {
    MaterialAsset m;
    m.base_color = glm::vec4(0.7f, 0.7f, 0.7f, 1.0f);
    m.metallic = 0.0f;
    m.roughness = 0.8f;
    const uint32_t mat = add_material(asset, m);
    add_plane(asset, 20.0f, glm::mat4(1.0f), mat);
    box_mesh = add_box(asset, glm::vec3(0.5f), glm::translate(glm::mat4(1.0f), {0.0f, 0.5f, 0.0f}), mat);
    if (wall) add_box(asset, {6.0f, 3.0f, 0.2f}, glm::translate(glm::mat4(1.0f), {0.0f, 3.0f, -3.0f}), mat);
  }
};

// Byte offset of the RGBA8 pixel where `world` lands in a kW x kH frame of `view`.
std::size_t pixel_of(const View& view, glm::vec3 world) {
  const glm::vec4 c = view.proj * view.view * glm::vec4(world, 1.0f);
  const int x = int((c.x / c.w * 0.5f + 0.5f) * kW), y = int((c.y / c.w * 0.5f + 0.5f) * kH);
  return (std::size_t(y) * kW + x) * 4;
}

// The same frame rendered with its lights' shadows off, for comparisons.
HostImage render_unshadowed(DeferredRenderer& renderer, const GpuScene& scene, FrameDescription f) {
  for (LocalLight& l : f.lights) l.cast_shadows = false;
  renderer.render(f, scene);
  return renderer.read_output();
}

LocalLight shadow_spot(glm::vec3 position, glm::vec3 target) {
  LocalLight l;
  l.type = LocalLightType::spot;
  l.position = position;
  l.direction = glm::normalize(target - position);
  l.radius = 12.0f;
  l.outer_angle = 0.7f;
  l.inner_angle = 0.5f;
  l.intensity = 1.8f;
  l.cast_shadows = true;
  return l;
}

// Adds `light` to `f` with a shadow list of every opaque DrawPart (every object is a caster in
// these scenes): a spot's one projection or a point light's six cube faces.
void add_shadowed_light(FrameDescription& f, LocalLight light) {
  ShadowList list;
  if (light.type == LocalLightType::point) {
    list.faces = 6;
    list.view_proj = point_shadow_view_projs(light);
  } else {
    list.view_proj[0] = spot_shadow_view_proj(light);
  }
  list.parts = f.opaque;
  light.shadow_list = static_cast<int32_t>(f.shadow_lists.size());
  f.shadow_lists.push_back(std::move(list));
  f.lights.push_back(light);
}

FrameDescription frame_with_shadow(const SceneAsset& asset, const GpuScene& scene, const LocalLight& light,
                                   glm::vec3 eye, glm::vec3 target) {
  FrameDescription f;
  f.view = make_view(glm::inverse(glm::lookAt(eye, target, glm::vec3(0, 1, 0))), 0.9f, float(kW) / float(kH), 0.1f, 60.0f);
  scene.append_draws(asset, glm::mat4(1.0f), f.opaque);
  f.ambient = glm::vec3(0.02f);
  add_shadowed_light(f, light);
  return f;
}

TEST_F(VulkanTest, SpotLightCastsABoxShadowOntoTheFloorMatchingGolden) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const ShadowScene s(false);
  const auto scene = renderer.upload(s.asset);
  const LocalLight light = shadow_spot({-2.5f, 4.0f, 1.5f}, {0.0f, 0.0f, 0.0f});
  const FrameDescription f = frame_with_shadow(s.asset, *scene, light, {1.0f, 4.0f, 6.0f}, {0.5f, 0.0f, -0.5f});
  const FrameStats stats = renderer.render(f, *scene);
  ASSERT_EQ(stats.lights.size(), 1u);
  EXPECT_TRUE(stats.lights[0].shadowed);
  EXPECT_FLOAT_EQ(stats.lights[0].shadow_strength, 1.0f);
  EXPECT_EQ(stats.shadow_maps, 1u);
  EXPECT_EQ(stats.shadow_draws, 2u);
  const HostImage shadowed = renderer.read_output();
  const auto r = testing::check_golden("spot_shadow_box", shadowed);
  EXPECT_TRUE(r.passed) << r.message;

  // The shadow darkens the floor behind the box (away from the light) and nowhere else:
  // no acne on the lit floor at the default bias.
  const HostImage lit = render_unshadowed(renderer, *scene, f);
  auto pixel = [&](glm::vec3 world) { return pixel_of(f.view, world); };
  const std::size_t behind = pixel({1.3f, 0.0f, -0.9f});  // on the far side of the box from the light
  EXPECT_LT(int(shadowed.pixels[behind]) + 20, int(lit.pixels[behind])) << "no shadow behind the box";
  int acne = 0, checked = 0;
  for (float x = -3.0f; x <= 0.0f; x += 0.25f)
    for (float z = 0.5f; z <= 2.5f; z += 0.25f) {  // the lit floor between the light and the box
      const std::size_t p = pixel({x, 0.0f, z});
      ++checked;
      if (std::abs(int(shadowed.pixels[p]) - int(lit.pixels[p])) > 2) ++acne;
    }
  EXPECT_EQ(acne, 0) << acne << " of " << checked << " lit floor samples are darkened (shadow acne)";
}

TEST_F(VulkanTest, BoxShadowTouchesTheBoxAtTheDefaultBias) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const ShadowScene s(false);
  const auto scene = renderer.upload(s.asset);
  // Light low and to the side: the shadow starts right at the box's base on the far side.
  const LocalLight light = shadow_spot({-4.0f, 2.0f, 0.0f}, {0.0f, 0.3f, 0.0f});
  // Seen from the +X side, so the floor right at the box's far face is in view.
  const FrameDescription f = frame_with_shadow(s.asset, *scene, light, {3.0f, 5.0f, 2.5f}, {0.5f, 0.0f, 0.0f});
  renderer.render(f, *scene);
  const HostImage shadowed = renderer.read_output();
  const HostImage lit = render_unshadowed(renderer, *scene, f);
  // Floor points just past the box's far face (x = 0.5): in shadow already 2 cm from it.
  for (float gap : {0.02f, 0.1f, 0.3f}) {
    const std::size_t p = pixel_of(f.view, {0.5f + gap, 0.0f, 0.0f});
    EXPECT_LT(int(shadowed.pixels[p]) + 15, int(lit.pixels[p])) << "peter-panning: floor " << gap << " m behind the box is lit";
  }
}

TEST_F(VulkanTest, HiddenShadowCastingLightRendersNoShadowMap) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const ShadowScene s(true);
  const auto scene = renderer.upload(s.asset);
  const LocalLight light = shadow_spot({0.0f, 2.0f, -6.0f}, {0.0f, 0.0f, -7.0f});  // behind the wall
  const FrameDescription f = frame_with_shadow(s.asset, *scene, light, {0.0f, 2.0f, 6.0f}, {0.0f, 1.0f, 0.0f});
  const FrameStats stats = renderer.render(f, *scene);
  EXPECT_EQ(stats.lights[0].lit_pixels, 0u);
  EXPECT_EQ(stats.shadow_maps, 1u);  // recorded...
  if (context().info().conditional_rendering) {
    EXPECT_EQ(stats.shadow_maps_lit_nothing, 1u);  // ...predicated on a query that found nothing...
    // ...and the device ran none of its draws (pipeline statistics), nor the light's shading.
    if (stats.observed) {
      EXPECT_EQ(stats.lights[0].shadow_vertices, 0u);
      EXPECT_EQ(stats.lights[0].shading_vertices, 0u);
    }
  }
  // The same light in view: its shadow map's draws do run.
  const LocalLight seen = shadow_spot({0.0f, 2.0f, 1.0f}, {0.0f, 0.0f, 0.0f});
  const FrameStats visible =
      renderer.render(frame_with_shadow(s.asset, *scene, seen, {0.0f, 2.0f, 6.0f}, {0.0f, 1.0f, 0.0f}), *scene);
  EXPECT_GT(visible.lights[0].lit_pixels, 0u);
  if (visible.observed) {
    EXPECT_GT(visible.lights[0].shadow_vertices, 0u);
  }
}

// The box on the floor under one shadow-casting spot, seen from the front: the scene of the
// tests of what the shadow path may skip or change.
struct BoxUnderASpot {
  PipelineCache cache;
  DeferredRenderer renderer;
  const ShadowScene s{false};
  std::unique_ptr<GpuScene> scene;
  FrameDescription f;
  explicit BoxUnderASpot(const Context& ctx)
      : cache(ctx, ""), renderer(ctx, cache, {kW, kH}), scene(renderer.upload(s.asset)),
        f(frame_with_shadow(s.asset, *scene, shadow_spot({2.0f, 4.0f, 2.0f}, {0.0f, 0.0f, 0.0f}), {0.0f, 3.0f, 6.0f},
                            {0.0f, 0.5f, 0.0f})) {}
};

// A shadow-casting light whose shadow list holds no caster (nothing inside its frustum) gets
// no shadow map: the image is the unshadowed one and no shadow pass is recorded. With the
// casters back, the map is rendered again.
TEST_F(VulkanTest, ShadowCastingLightWithoutCastersRendersNoShadowMapAndTheSameImage) {
  BoxUnderASpot box(context());
  DeferredRenderer& renderer = box.renderer;
  const GpuScene* scene = box.scene.get();
  FrameDescription& f = box.f;
  EXPECT_EQ(renderer.render(f, *scene).shadow_maps, 1u);
  f.shadow_lists[0].parts.clear();
  const FrameStats stats = renderer.render(f, *scene);
  EXPECT_EQ(stats.shadow_maps, 0u);
  EXPECT_EQ(stats.shadow_draws, 0u);
  const HostImage image = renderer.read_output();
  EXPECT_EQ(render_unshadowed(renderer, *scene, f).pixels, image.pixels);
}

// Kept shadow maps (RendererSettings::shadow_cache): two shadowed spots share the one local
// map, each list with its extraction's cache key. The second frame copies both from the kept
// maps (no shadow draw) and gives the first frame's image exactly; a list with a new key is
// rendered again and, its caster moved, gives the image the cache-less renderer gives; with the
// cache off nothing is reused.
TEST_F(VulkanTest, KeptShadowMapsAreCopiedForAnEqualKeyAndRenderedAgainForANewOne) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const ShadowScene s(false);
  const auto scene = renderer.upload(s.asset);
  FrameDescription f =
      frame_with_shadow(s.asset, *scene, shadow_spot({-2.5f, 4.0f, 1.5f}, {0.0f, 0.0f, 0.0f}), {1.0f, 4.0f, 6.0f}, {0.5f, 0.0f, -0.5f});
  add_shadowed_light(f, shadow_spot({2.5f, 4.0f, 1.0f}, {0.0f, 0.0f, 0.0f}));
  f.shadow_lists[0].cache_key = 1001;
  f.shadow_lists[1].cache_key = 1002;
  const FrameStats first = renderer.render(f, *scene);
  EXPECT_EQ(first.shadow_maps, 2u);
  EXPECT_EQ(first.shadow_maps_reused, 0u);
  EXPECT_GT(first.shadow_draws, 0u);
  const HostImage rendered = renderer.read_output();
  const FrameStats second = renderer.render(f, *scene);
  EXPECT_EQ(second.shadow_maps, 2u);
  EXPECT_EQ(second.shadow_maps_reused, 2u);
  EXPECT_EQ(second.shadow_draws, 0u);
  EXPECT_EQ(renderer.read_output().pixels, rendered.pixels);

  // The box moves: its list says so with a new key (the other light's list keeps its key).
  for (ShadowList& l : f.shadow_lists)
    for (DrawPart& part : l.parts)
      if (part.primitive == s.box_mesh) part.world = glm::translate(glm::mat4(1.0f), {0.8f, 0.0f, 0.3f}) * part.world;
  for (DrawPart& part : f.opaque)
    if (part.primitive == s.box_mesh) part.world = glm::translate(glm::mat4(1.0f), {0.8f, 0.0f, 0.3f}) * part.world;
  f.shadow_lists[0].cache_key = 1003;
  f.shadow_lists[1].cache_key = 1004;
  const FrameStats moved = renderer.render(f, *scene);
  EXPECT_EQ(moved.shadow_maps_reused, 0u);
  const HostImage moved_image = renderer.read_output();
  EXPECT_NE(moved_image.pixels, rendered.pixels);
  renderer.settings().shadow_cache = false;
  const FrameStats uncached = renderer.render(f, *scene);
  EXPECT_EQ(uncached.shadow_maps_reused, 0u);
  EXPECT_EQ(renderer.read_output().pixels, moved_image.pixels);
  EXPECT_EQ(renderer.render(f, *scene).shadow_maps_reused, 0u);
  // Back on: the moved frame's maps were kept, the cache-less frames did not disturb them.
  renderer.settings().shadow_cache = true;
  EXPECT_EQ(renderer.render(f, *scene).shadow_maps_reused, 2u);
  EXPECT_EQ(renderer.read_output().pixels, moved_image.pixels);
}

// The full-screen baseline (RendererSettings::lighting full_screen) renders each shadowed light's
// map before its pass too: the same shadow as the stencil-volume path (found by the error
// benchmark, where the full-screen baseline sampled a stale map).
TEST_F(VulkanTest, FullScreenLightPassesRenderShadowsLikeVolumes) {
  BoxUnderASpot box(context());
  DeferredRenderer& renderer = box.renderer;
  const GpuScene* scene = box.scene.get();
  const FrameDescription& f = box.f;
  renderer.render(f, *scene);
  const HostImage volumes = renderer.read_output();
  renderer.settings().lighting = render::LightingMethod::full_screen;
  const FrameStats stats = renderer.render(f, *scene);
  EXPECT_EQ(stats.shadow_maps, 1u);
  const auto r = testing::compare_images(renderer.read_output(), volumes, {1.5f / 255.0f, 0.0f, 2.0f / 255.0f});
  EXPECT_TRUE(r.passed) << r.message;
  EXPECT_NE(render_unshadowed(renderer, *scene, f).pixels, volumes.pixels) << "the scene shows no shadow";
}

// RendererSettings::shadow_filter_taps: 9 (3x3) is the default and renders the goldens; 1 tap
// and 16 taps change the image only along the shadow's edge (a few percent of the pixels), and
// the two differ from each other there.
TEST_F(VulkanTest, ShadowFilterTapsChangeOnlyThePenumbra) {
  BoxUnderASpot box(context());
  DeferredRenderer& renderer = box.renderer;
  const GpuScene* scene = box.scene.get();
  const FrameDescription& f = box.f;
  auto render_with = [&](uint32_t taps) {
    renderer.settings().shadow_filter_taps = taps;
    renderer.render(f, *scene);
    return renderer.read_output();
  };
  const HostImage nine = render_with(9), one = render_with(1), sixteen = render_with(16);
  renderer.settings() = RendererSettings{};
  renderer.render(f, *scene);
  EXPECT_EQ(renderer.read_output().pixels, nine.pixels) << "the default is not 9 taps";
  auto differing = [](const HostImage& a, const HostImage& b) {
    std::size_t n = 0;
    for (std::size_t p = 0; p < std::size_t(a.width) * a.height; ++p)
      for (int c = 0; c < 3; ++c)
        if (a.pixels[p * 4 + c] != b.pixels[p * 4 + c]) {
          ++n;
          break;
        }
    return n;
  };
  const std::size_t d = differing(one, sixteen), pixels = std::size_t(kW) * kH;
  std::printf("1 vs 16 shadow taps: %zu of %zu pixels differ\n", d, pixels);
  EXPECT_GT(d, 30u);
  EXPECT_LT(d, pixels / 20);
  EXPECT_EQ(shadow_kernel_width(9), 3u);
  EXPECT_EQ(shadow_kernel_width(12), 3u);
  EXPECT_EQ(shadow_kernel_width(0), 1u);
  EXPECT_EQ(shadow_kernel_width(100), 4u);
}

TEST(Shadows, StrengthFadesContinuouslyWithLightSize) {
  LocalLight l;
  l.cast_shadows = true;
  l.shadow_fade_start = 0.4f;
  l.shadow_off_size = 0.2f;
  EXPECT_FLOAT_EQ(shadow_strength(l, 0.5f), 1.0f);
  EXPECT_FLOAT_EQ(shadow_strength(l, 0.2f), 0.0f);
  EXPECT_FLOAT_EQ(shadow_strength(l, 0.1f), 0.0f);
  // No pop: small steps in size give small steps in strength.
  float previous = shadow_strength(l, 0.1f);
  for (float size = 0.1f; size <= 0.5f; size += 0.001f) {
    const float s = shadow_strength(l, size);
    EXPECT_LE(std::abs(s - previous), 0.006f) << "at size " << size;
    previous = s;
  }
  l.cast_shadows = false;
  EXPECT_FLOAT_EQ(shadow_strength(l, 1.0f), 0.0f);
}


// "A light that fades its shadow over distance": the same light and box seen from three
// distances; near the shadow is full, in between it is fading, far the light casts none.
TEST_F(VulkanTest, ShadowFadesWithDistanceAtThreeDistancesMatchingGoldens) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const ShadowScene s(false);
  const auto scene = renderer.upload(s.asset);
  LocalLight light = shadow_spot({-2.5f, 4.0f, 1.5f}, {0.0f, 0.0f, 0.0f});
  light.radius = 8.0f;
  light.shadow_fade_start = 1.2f;
  light.shadow_off_size = 0.6f;
  const char* names[] = {"spot_shadow_fade_near", "spot_shadow_fade_mid", "spot_shadow_fade_far"};
  const float distances[] = {8.0f, 18.0f, 30.0f};
  float strengths[3];
  for (int i = 0; i < 3; ++i) {
    const glm::vec3 eye = glm::vec3(0.0f, 0.0f, 0.0f) + glm::normalize(glm::vec3(0.3f, 0.6f, 1.0f)) * distances[i];
    FrameDescription f = frame_with_shadow(s.asset, *scene, light, eye, {0.0f, 0.3f, 0.0f});
    f.view = make_view(glm::inverse(f.view.view), 0.5f, float(kW) / float(kH), 0.1f, 80.0f);
    const FrameStats stats = renderer.render(f, *scene);
    strengths[i] = stats.lights.at(0).shadow_strength;
    const auto r = testing::check_golden(names[i], renderer.read_output());
    EXPECT_TRUE(r.passed) << r.message;
  }
  std::printf("shadow strength at distances 8 / 18 / 30: %.2f / %.2f / %.2f\n", strengths[0], strengths[1], strengths[2]);
  EXPECT_FLOAT_EQ(strengths[0], 1.0f);
  EXPECT_GT(strengths[1], 0.0f);
  EXPECT_LT(strengths[1], 1.0f);
  EXPECT_FLOAT_EQ(strengths[2], 0.0f);
}

TEST_F(VulkanTest, CornellBoxSpotAndPointShadowsMatchGolden) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const SceneAsset asset = load_gltf(render::asset_path("gltf/CornellBox/CornellBox.glb"));
  const auto scene = renderer.upload(asset);
  const Bounds b = asset.world_bounds();
  const glm::vec3 centre = 0.5f * (b.min + b.max);
  const float size = glm::length(b.max - b.min);
  LocalLight spot = shadow_spot(centre + glm::vec3(0.15f, 0.3f, 0.3f) * size, centre - glm::vec3(0.0f, 0.35f, 0.0f) * size);
  spot.radius = size;
  spot.outer_angle = 0.6f;
  spot.intensity = 1.2f;
  LocalLight point;
  point.position = centre + glm::vec3(-0.2f, 0.05f, 0.1f) * size;
  point.radius = 0.7f * size;
  point.color = glm::vec3(1.0f, 0.7f, 0.4f);
  point.intensity = 1.2f;
  point.cast_shadows = true;
  FrameDescription f;
  f.view = frame_bounds(b.min, b.max, {0.0f, 0.0f, 1.0f}, 0.8f, float(kW) / float(kH));
  scene->append_draws(asset, glm::mat4(1.0f), f.opaque);
  f.ambient = glm::vec3(0.02f);
  add_shadowed_light(f, spot);
  add_shadowed_light(f, point);
  const FrameStats stats = renderer.render(f, *scene);
  EXPECT_TRUE(stats.lights.at(0).shadowed);
  EXPECT_TRUE(stats.lights.at(1).shadowed);
  EXPECT_EQ(stats.shadow_maps, 2u);  // one map, rendered twice in turn
  const auto r = testing::check_golden("cornellbox_spot_point_shadows", renderer.read_output());
  EXPECT_TRUE(r.passed) << r.message;
}


// Point lights: six cube faces in a 3x2 grid of 341x341 tiles inside the same 1024x1024 map.
// A shadow-casting point light beside and above the box: its shadows fall in several cube faces.
FrameDescription point_light_beside_the_box(const ShadowScene& s, const GpuScene& scene) {
  LocalLight light;
  light.position = {-1.5f, 1.6f, 0.8f};
  light.radius = 6.0f;
  light.intensity = 2.0f;
  light.cast_shadows = true;
  return frame_with_shadow(s.asset, scene, light, {1.5f, 4.5f, 5.0f}, {0.0f, 0.0f, -0.5f});
}

// Lit floor samples around the point light of point_light_beside_the_box, on its own side,
// darkened in `shadowed` against `lit` beyond 2/255: acne, or taps leaking across cube faces.
int cube_acne(const FrameDescription& f, const HostImage& shadowed, const HostImage& lit, int* checked = nullptr) {
  int acne = 0, n = 0;
  for (float x = -3.5f; x <= -1.0f; x += 0.25f)
    for (float z = -0.5f; z <= 2.5f; z += 0.25f) {
      const std::size_t p = pixel_of(f.view, {x, 0.0f, z});
      ++n;
      if (std::abs(int(shadowed.pixels[p]) - int(lit.pixels[p])) > 2) ++acne;
    }
  if (checked) *checked = n;
  return acne;
}

TEST_F(VulkanTest, PointLightCastsCubeShadowsInTheSameMapMatchingGolden) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const ShadowScene s(false);
  const auto scene = renderer.upload(s.asset);
  const FrameDescription f = point_light_beside_the_box(s, *scene);
  const FrameStats stats = renderer.render(f, *scene);
  EXPECT_TRUE(stats.lights.at(0).shadowed);
  EXPECT_EQ(stats.shadow_draws, 6u * 2u);
  const HostImage shadowed = renderer.read_output();
  const auto r = testing::check_golden("point_cube_shadow_box", shadowed);
  EXPECT_TRUE(r.passed) << r.message;

  const HostImage lit = render_unshadowed(renderer, *scene, f);
  auto pixel = [&](glm::vec3 world) { return pixel_of(f.view, world); };
  // Behind the box, away from the light: shadowed.
  const std::size_t behind = pixel({1.0f, 0.0f, -0.6f});
  EXPECT_LT(int(shadowed.pixels[behind]) + 15, int(lit.pixels[behind]));
  // The floor around the light on its own side: no acne, across face boundaries too.
  int checked = 0;
  const int acne = cube_acne(f, shadowed, lit, &checked);
  EXPECT_EQ(acne, 0) << acne << " of " << checked << " lit floor samples darkened";
}

// RendererSettings::shadow_map_size: a larger map moves the spot's shadow closer to the one a
// 4096 map casts (the error falls with every doubling), and a point light's six faces land in
// the map's 3x2 grid at every size (its image stays within a small FLIP of the 1024 default,
// which renders the golden above).
TEST_F(VulkanTest, ShadowMapSizeConvergesAndKeepsTheCubeGrid) {
  EXPECT_EQ(shadow_map_size_of(1024), 1024u);
  EXPECT_EQ(shadow_map_size_of(700), 512u);
  EXPECT_EQ(shadow_map_size_of(0), 256u);
  EXPECT_EQ(shadow_map_size_of(100000), 4096u);
  BoxUnderASpot box(context());
  DeferredRenderer& renderer = box.renderer;
  auto render_at = [&](DeferredRenderer& r, const GpuScene& scene, const FrameDescription& f, uint32_t size) {
    r.settings().shadow_map_size = size;
    r.render(f, scene);
    return r.read_output();
  };
  const HostImage truth = render_at(renderer, *box.scene, box.f, 4096);
  double previous = 1.0, at_256 = 0.0;
  for (uint32_t size : {256u, 512u, 1024u, 2048u}) {
    const double e = flip(truth, render_at(renderer, *box.scene, box.f, size)).mean;
    std::printf("spot shadow at %u against 4096: mean FLIP %.5f\n", size, e);
    EXPECT_LT(e, previous) << size;
    previous = e;
    if (size == 256u) at_256 = e;
  }
  EXPECT_GT(at_256, 2.0 * previous) << "the map's size barely matters: is it used?";

  const ShadowScene s(false);
  const auto scene = renderer.upload(s.asset);
  const FrameDescription f = point_light_beside_the_box(s, *scene);
  const HostImage cube_1024 = render_at(renderer, *scene, f, 1024);
  const HostImage lit = render_unshadowed(renderer, *scene, f);
  for (uint32_t size : {256u, 512u, 2048u}) {
    const HostImage cube = render_at(renderer, *scene, f, size);
    const FlipResult e = flip(cube_1024, cube);
    const int acne = cube_acne(f, cube, lit);
    std::printf("point shadow at %u against 1024: mean FLIP %.5f, p99 %.5f; %d lit floor samples darkened\n", size,
                e.mean, e.p99, acne);
    EXPECT_LT(e.mean, size == 256u ? 0.012 : 0.006) << size;
    EXPECT_EQ(acne, 0) << size << ": taps leaked into a neighbouring cube face";
  }
}

}  // namespace
}  // namespace halogen::render
