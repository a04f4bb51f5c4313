// The forward transparent pass (label `transparent`): the four lights picked per object and the
// back-to-front order on the CPU; on the device, glass in front of a lit wall and three
// overlapping panes seen from both sides (goldens, and the front pane's colour winning where all
// three overlap), and no pass for a frame without transparents.
#include <filesystem>
#include <fstream>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/render/cascades.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/draw_tree.h"
#include "halogen/render/error.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/render/scene_description.h"
#include "halogen/render/transparent.h"
#include "halogen/testing/golden.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::render {
namespace {

using testing::VulkanTest;

constexpr uint32_t kW = 320, kH = 180;

LocalLight point(glm::vec3 p, float radius, float intensity = 1.0f) {
  LocalLight l;
  l.position = p;
  l.radius = radius;
  l.intensity = intensity;
  return l;
}

const Bounds kUnitBox{glm::vec3(-0.5f), glm::vec3(0.5f)};

TEST(TransparentLights, TheFourStrongestAtTheBoundsArePickedStrongestFirst) {
  std::vector<LocalLight> lights = {point({3.0f, 0, 0}, 4.0f),         // 0: reaches, far
                                    point({0.0f, 2.0f, 0}, 4.0f, 3.0f),  // 1: strongest
                                    point({0, 0, 9.0f}, 2.0f, 50.0f),   // 2: cannot reach the box
                                    point({0, 0, 1.0f}, 4.0f),          // 3: close
                                    point({-1.5f, 0, 0}, 4.0f),         // 4
                                    point({0, -4.0f, 0}, 4.0f)};        // 5: weakest that reaches
  const auto pick = pick_transparent_lights(lights, kUnitBox);
  EXPECT_EQ(pick[0], 1u);
  // 3 and 4 both lie 0.5 and 1.0 from the box: 3 is nearer.
  EXPECT_EQ(pick[1], 3u);
  EXPECT_EQ(pick[2], 4u);
  EXPECT_EQ(pick[3], 0u);
  EXPECT_GT(light_contribution(lights[5], kUnitBox), 0.0f);  // reaches, but fifth
  EXPECT_EQ(light_contribution(lights[2], kUnitBox), 0.0f);
}

TEST(TransparentLights, EqualContributionsGoToTheLowerIndexAndMissingOnesAreNoLight) {
  const std::vector<LocalLight> lights = {point({0, 0, 30.0f}, 1.0f), point({2.0f, 0, 0}, 3.0f),
                                          point({-2.0f, 0, 0}, 3.0f)};
  const auto pick = pick_transparent_lights(lights, kUnitBox);
  EXPECT_EQ(pick[0], 1u);
  EXPECT_EQ(pick[1], 2u);
  EXPECT_EQ(pick[2], kNoLight);
  EXPECT_EQ(pick[3], kNoLight);
}

TEST(TransparentLights, ASpotWhoseConeMissesTheBoxBringsNothingAndOneAimedAtItDoes) {
  LocalLight spot = point({0, 3.0f, 0}, 6.0f);
  spot.type = LocalLightType::spot;
  spot.inner_angle = 0.2f;
  spot.outer_angle = 0.3f;
  spot.direction = glm::vec3(0, 1, 0);  // away from the box
  EXPECT_EQ(light_contribution(spot, kUnitBox), 0.0f);
  spot.direction = glm::vec3(0, -1, 0);
  EXPECT_GT(light_contribution(spot, kUnitBox), 0.0f);
  LocalLight nan = point({0, 1.0f, 0}, 3.0f);
  nan.intensity = NAN;
  EXPECT_EQ(light_contribution(nan, kUnitBox), 0.0f);
}

TEST(TransparentOrder, BackToFrontKeepsTheListOrderForEqualDepths) {
  std::vector<TransparentPart> parts(5);
  const float depth[] = {2.0f, 7.0f, 2.0f, 9.0f, 7.0f};
  for (uint32_t i = 0; i < 5; ++i) {
    parts[i].part.primitive = i;
    parts[i].view_depth = depth[i];
  }
  sort_back_to_front(parts);
  const uint32_t order[] = {3, 1, 4, 0, 2};
  for (uint32_t i = 0; i < 5; ++i) EXPECT_EQ(parts[i].part.primitive, order[i]) << i;
}

TEST(TransparentScene, ABoxWithAnOpacityBelowOneIsTransparentAndCastsNoShadow) {
  const auto dir = std::filesystem::path(testing::test_output_dir()) / "transparent";
  std::filesystem::create_directories(dir);
  const auto file = dir / "glass.json";
  std::ofstream(file) << R"({"boxes": [{"half_extents": [1, 1, 0.05], "opacity": 0.3},
                                         {"half_extents": [1, 1, 1], "position": [0, 0, -3]}],
                              "lights": [{"type": "point", "position": [0, 1, 1], "radius": 4}]})";
  const LoadedScene scene = load_scene_file(file.string());
  ASSERT_EQ(scene.asset.materials.size(), 2u);
  EXPECT_TRUE(scene.asset.materials[0].alpha_blend);
  EXPECT_FLOAT_EQ(scene.asset.materials[0].base_color.a, 0.3f);
  EXPECT_FALSE(scene.asset.materials[1].alpha_blend);
  EXPECT_EQ(material_draw_flags(scene.asset.materials[0]) & (kDrawShadowCaster | kDrawTransparent), kDrawTransparent);
  const FrameDescription f = frame_for_scene(scene, 16.0f / 9.0f);
  ASSERT_EQ(f.transparent.size(), 1u);
  EXPECT_EQ(f.opaque.size(), 1u);
  EXPECT_EQ(f.transparent[0].lights[0], 0u);

  std::ofstream(file) << R"({"boxes": [{"opacity": 1.5}]})";
  try {
    load_scene_file(file.string());
    FAIL() << "an opacity of 1.5 was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("boxes[0].opacity"), std::string::npos) << e.what();
  }
}

MaterialAsset matte(glm::vec3 color, float opacity = 1.0f, float roughness = 0.7f) {
  MaterialAsset m;
  m.base_color = glm::vec4(color, opacity);
  m.metallic = 0.0f;
  m.roughness = roughness;
  m.alpha_blend = opacity < 1.0f;
  return m;
}

struct Fixture {
  PipelineCache cache;
  DeferredRenderer renderer;
  explicit Fixture(const Context& ctx) : cache(ctx, ""), renderer(ctx, cache, {kW, kH}) {}
};

FrameDescription frame_looking(const SceneAsset& asset, const GpuScene& scene, glm::vec3 eye, glm::vec3 target) {
  FrameDescription f;
  f.view = make_view(glm::inverse(glm::lookAt(eye, target, glm::vec3(0, 1, 0))), 0.9f, float(kW) / float(kH), 0.1f, 60.0f);
  scene.append_draws(asset, glm::mat4(1.0f), f.opaque);
  f.ambient = glm::vec3(0.05f);
  return f;
}

glm::vec3 pixel(const HostImage& img, uint32_t x, uint32_t y) {
  const std::byte* p = img.pixels.data() + (std::size_t(y) * img.width + x) * 4;
  return glm::vec3(std::to_integer<int>(p[0]), std::to_integer<int>(p[1]), std::to_integer<int>(p[2])) / 255.0f;
}

// A lit wall with a pane of blue-green glass in front of its left half; the sun and a point
// light in front of the wall light both.
SceneAsset glass_scene(bool with_glass) {
  SceneAsset s;
  const uint32_t wall = add_material(s, matte(glm::vec3(0.7f, 0.6f, 0.5f)));
  add_plane(s, 20.0f, glm::mat4(1.0f), wall);
  add_box(s, {4.0f, 2.5f, 0.2f}, glm::translate(glm::mat4(1.0f), {0.0f, 2.5f, -2.0f}), wall);
  if (with_glass) {
    const uint32_t glass = add_material(s, matte(glm::vec3(0.2f, 0.6f, 0.7f), 0.35f, 0.1f));
    add_box(s, {1.2f, 1.2f, 0.02f}, glm::translate(glm::mat4(1.0f), {-1.2f, 1.6f, 0.0f}), glass);
  }
  return s;
}

TEST_F(VulkanTest, GlassInFrontOfALitWallTintsWhatIsBehindItAndMatchesGolden) {
  Fixture fx(context());
  HostImage images[2];
  for (int with_glass = 0; with_glass < 2; ++with_glass) {
    const SceneAsset asset = glass_scene(with_glass);
    const auto scene = fx.renderer.upload(asset);
    FrameDescription f = frame_looking(asset, *scene, {0.0f, 1.8f, 5.0f}, {0.0f, 1.6f, -2.0f});
    f.lights.push_back(point({0.5f, 2.0f, -0.8f}, 4.0f, 1.5f));
    DirectionalLight sun;
    sun.direction = glm::normalize(glm::vec3(0.3f, -0.6f, -1.0f));
    sun.intensity = 0.5f;
    f.suns.push_back(sun);
    move_transparents(f, asset);
    ASSERT_EQ(f.transparent.size(), with_glass ? 1u : 0u);
    const FrameStats stats = fx.renderer.render(f, *scene);
    const PassStats* pass = stats.pass("transparent");
    ASSERT_NE(pass, nullptr);
    EXPECT_EQ(pass->recorded, bool(with_glass));
    EXPECT_EQ(stats.transparent_draws, with_glass ? 1u : 0u);
    if (!with_glass) {
      EXPECT_EQ(pass->culled, "no work: no transparent parts");
    } else {
      EXPECT_EQ(f.transparent[0].lights[0], 0u);
    }
    images[with_glass] = fx.renderer.read_output();
  }
  // Behind the glass (left of centre) the wall turns towards the glass's blue-green; the right
  // half, where there is no glass, is untouched.
  const glm::vec3 behind_before = pixel(images[0], 105, 80), behind_after = pixel(images[1], 105, 80);
  EXPECT_LT(behind_after.r / behind_after.b, 0.9f * (behind_before.r / behind_before.b))
      << "wall " << behind_before.r << "," << behind_before.b << " through glass " << behind_after.r << ","
      << behind_after.b;
  for (uint32_t y = 10; y < kH; y += 20) EXPECT_EQ(pixel(images[0], 260, y), pixel(images[1], 260, y)) << y;
  const auto r = testing::check_golden("transparent_glass_wall", images[1]);
  EXPECT_TRUE(r.passed) << r.message;
}

// Three overlapping panes, red nearest +z, then green, then blue, over a dark floor.
SceneAsset three_panes() {
  SceneAsset s;
  const uint32_t floor = add_material(s, matte(glm::vec3(0.25f)));
  add_plane(s, 20.0f, glm::mat4(1.0f), floor);
  const glm::vec3 colors[3] = {{0.9f, 0.1f, 0.1f}, {0.1f, 0.9f, 0.1f}, {0.1f, 0.1f, 0.9f}};
  for (int i = 0; i < 3; ++i) {
    MaterialAsset m = matte(colors[i], 0.6f);
    m.double_sided = true;
    m.emissive = colors[i] * 0.3f;  // visible from both sides whatever the lights
    const uint32_t mat = add_material(s, m);
    add_plane(s, 1.6f, glm::translate(glm::mat4(1.0f), {0.35f * (i - 1), 1.2f, -1.0f * i}) *
                           glm::rotate(glm::mat4(1.0f), glm::radians(90.0f), glm::vec3(1, 0, 0)), mat);
  }
  return s;
}

TEST_F(VulkanTest, ThreeOverlappingPanesAreSortedRightFromBothSides) {
  Fixture fx(context());
  const SceneAsset asset = three_panes();
  const auto scene = fx.renderer.upload(asset);
  struct Side {
    glm::vec3 eye;
    int front;  // the colour channel of the pane nearest the eye
    const char* golden;
  } sides[2] = {{{0.6f, 1.4f, 4.0f}, 0, "transparent_panes_front"}, {{-0.6f, 1.4f, -6.0f}, 2, "transparent_panes_back"}};
  for (const Side& side : sides) {
    FrameDescription f = frame_looking(asset, *scene, side.eye, {0.0f, 1.2f, -1.0f});
    DirectionalLight sun;
    sun.direction = glm::normalize(glm::vec3(0.2f, -1.0f, 0.1f));
    sun.intensity = 0.6f;
    f.suns.push_back(sun);
    move_transparents(f, asset);
    ASSERT_EQ(f.transparent.size(), 3u);
    for (std::size_t i = 1; i < 3; ++i) EXPECT_GE(f.transparent[i - 1].view_depth, f.transparent[i].view_depth);
    fx.renderer.render(f, *scene);
    const HostImage img = fx.renderer.read_output();
    // Where all three overlap (the image centre, towards the middle pane), the pane nearest
    // the eye is drawn last and its colour leads.
    const glm::vec3 c = pixel(img, kW / 2, kH / 2);
    for (int ch = 0; ch < 3; ++ch) {
      if (ch == side.front) continue;
      EXPECT_GT(c[side.front], c[ch]) << side.golden << " channel " << ch;
    }
    const auto r = testing::check_golden(side.golden, img);
    EXPECT_TRUE(r.passed) << r.message;
  }
}

// A pane of glass standing in the sun, half of it in the shadow of a slab: the talk's
// forward pass leaves the pane evenly lit; with transparent_sun_shadow the shadowed half darkens
// and the lit half does not change.
TEST_F(VulkanTest, TheSunsShadowFallsOnGlassOnlyWhenAskedFor) {
  Fixture fx(context());
  SceneAsset asset;
  const uint32_t floor = add_material(asset, matte(glm::vec3(0.3f)));
  add_plane(asset, 20.0f, glm::mat4(1.0f), floor);
  MaterialAsset glass = matte(glm::vec3(0.9f, 0.9f, 0.9f), 0.5f, 0.6f);
  glass.double_sided = true;
  add_box(asset, {1.5f, 1.0f, 0.02f}, glm::translate(glm::mat4(1.0f), {0.0f, 1.2f, 0.0f}), add_material(asset, glass));
  // The slab: high above and in front of the pane's left half, out of view; the sun comes from
  // behind the camera at 45 degrees, so the slab's shadow covers that half of the pane.
  add_box(asset, {0.75f, 0.05f, 1.0f}, glm::translate(glm::mat4(1.0f), {-0.75f, 4.0f, 2.8f}), floor);
  const auto scene = fx.renderer.upload(asset);
  FrameDescription f = frame_looking(asset, *scene, {0.0f, 1.2f, 4.0f}, {0.0f, 1.2f, 0.0f});
  DirectionalLight sun;
  sun.direction = glm::normalize(glm::vec3(0.0f, -1.0f, -1.0f));
  sun.intensity = 1.5f;
  sun.cast_shadows = true;
  f.suns.push_back(sun);
  move_transparents(f, asset);
  ASSERT_EQ(f.transparent.size(), 1u);
  f.sun_shadow = compute_sun_shadow(f.view, sun, 0, f.origin);
  for (uint32_t c = 0; c < f.sun_shadow.count; ++c) f.sun_shadow.parts[c] = f.opaque;
  HostImage images[2];
  for (int on = 0; on < 2; ++on) {
    fx.renderer.settings().transparent_sun_shadow = on;
    fx.renderer.render(f, *scene);
    images[on] = fx.renderer.read_output();
  }
  fx.renderer.settings().transparent_sun_shadow = false;
  // The pane spans about x 100..220 of 320 at this distance; its halves at y = 90.
  const glm::vec3 left_off = pixel(images[0], 130, 90), left_on = pixel(images[1], 130, 90);
  const glm::vec3 right_off = pixel(images[0], 190, 90), right_on = pixel(images[1], 190, 90);
  EXPECT_NEAR(left_off.g, right_off.g, 0.02f) << "unshadowed, the pane is lit evenly";
  EXPECT_LT(left_on.g, left_off.g - 0.03f) << "the slab's shadow on the glass";
  EXPECT_NEAR(right_on.g, right_off.g, 0.01f) << "the lit half is unchanged";
}

}  // namespace
}  // namespace halogen::render
