// The decal pass and the weapon view-model pass: decals lit exactly like a surface of their
// colour (the intensity-channel fix), angle fade, the receiver mask, the depth-range split,
// the weapon lit like the same geometry in the world, its motion vectors, and goldens.
#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/render/decal_set.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/render/shared/gbuffer_encoding.h"
#include "halogen/render/vk_check.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/testing/golden.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::render {
namespace {

using testing::VulkanTest;

constexpr uint32_t kW = 320, kH = 180;
constexpr float kFov = 1.0f;

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

HostImage solid_image(uint32_t size, glm::u8vec4 texel) {
  HostImage image{size, size, 4, PixelType::u8, {}};
  for (uint32_t i = 0; i < size * size; ++i)
    for (int c = 0; c < 4; ++c) image.pixels.push_back(std::byte{texel[c]});
  return image;
}

// One kind: a solid sRGB colour, full coverage, surface normal and specular kept.
DecalSet solid_decal_set(glm::u8vec4 texel) {
  DecalSet set;
  set.size = 16;
  DecalKind kind;
  kind.name = "solid";
  kind.albedo = solid_image(16, texel);
  set.kinds.push_back(kind);
  return set;
}

// The projection box of a decal at `centre` on a surface facing `normal`, `size` wide.
glm::mat4 decal_box(glm::vec3 centre, glm::vec3 normal, float size, float depth = 0.5f) {
  const glm::vec3 n = glm::normalize(normal);
  const glm::vec3 up = std::abs(n.y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
  const glm::vec3 x = glm::normalize(glm::cross(up, n));
  const glm::vec3 y = glm::cross(n, x);
  glm::mat4 m(1.0f);
  m[0] = glm::vec4(x * size, 0.0f);
  m[1] = glm::vec4(y * size, 0.0f);
  m[2] = glm::vec4(n * depth, 0.0f);
  m[3] = glm::vec4(centre, 1.0f);
  return m;
}

MaterialAsset matte(glm::vec3 linear_colour) {
  MaterialAsset m;
  m.base_color = glm::vec4(linear_colour, 1.0f);
  m.metallic = 0.0f;
  m.roughness = 0.6f;
  return m;
}

// A wall facing +Z whose front face is at z = -2.8, seen from z = 3.
struct WallScene {
  SceneAsset asset;
  explicit WallScene(glm::vec3 colour) {
    const uint32_t mat = add_material(asset, matte(colour));
    add_box(asset, {6.0f, 3.0f, 0.2f}, glm::translate(glm::mat4(1.0f), {0.0f, 1.5f, -3.0f}), mat);
  }
};

View wall_view() {
  return make_view(glm::inverse(glm::lookAt(glm::vec3(0.0f, 1.5f, 3.0f), glm::vec3(0.0f, 1.5f, -3.0f), glm::vec3(0, 1, 0))),
                   kFov, float(kW) / float(kH), 0.1f, 40.0f);
}

LocalLight point_light(glm::vec3 position, float radius, float intensity) {
  LocalLight l;
  l.position = position;
  l.radius = radius;
  l.intensity = intensity;
  return l;
}

// Pixel index of `world` in a kW x kH frame of `view`.
std::size_t pixel_of(const View& view, glm::vec3 world) {
  const glm::vec4 c = view.proj * view.view * glm::vec4(world, 1.0f);
  const int x = int((c.x / c.w * 0.5f + 0.5f) * kW), y = int((c.y / c.w * 0.5f + 0.5f) * kH);
  return std::size_t(y) * kW + x;
}

int channel_diff(const HostImage& a, const HostImage& b, std::size_t pixel) {
  int worst = 0;
  for (int c = 0; c < 3; ++c)
    worst = std::max(worst, std::abs(int(uint8_t(a.pixels[pixel * 4 + c])) - int(uint8_t(b.pixels[pixel * 4 + c]))));
  return worst;
}

// "Reuse lighting of underlying surface": a solid decal on a grey wall renders as the wall
// would if it were painted the decal's colour, under ambient, the sun and a moving point
// light. The pre-baked light under the decal is fixed through the intensity channel; without
// the fix it would keep the wall's colour. `decal_precision` renders the decal (or, with
// `paint_instead`, the painted wall too), `painted_precision` the painted wall; returns the
// worst channel difference over the samples.
int decal_against_painted_wall(const Context& ctx, GBufferPrecision decal_precision, GBufferPrecision painted_precision,
                               bool paint_instead = false) {
  PipelineCache cache(ctx, "");
  RendererDesc decal_desc{kW, kH}, painted_desc{kW, kH};
  decal_desc.precision = decal_precision;
  painted_desc.precision = painted_precision;
  DeferredRenderer decal_renderer(ctx, cache, decal_desc), painted_renderer(ctx, cache, painted_desc);
  const glm::u8vec4 texel(40, 120, 200, 255);
  decal_renderer.set_decals(solid_decal_set(texel));
  const glm::vec3 decal_linear(srgb_to_linear(40 / 255.0f), srgb_to_linear(120 / 255.0f), srgb_to_linear(200 / 255.0f));
  const WallScene grey(glm::vec3(0.6f)), painted(decal_linear);
  const WallScene& first = paint_instead ? painted : grey;
  const auto grey_scene = decal_renderer.upload(first.asset);
  const auto painted_scene = painted_renderer.upload(painted.asset);

  int worst = 0, checked = 0, changed = 0;
  for (const float x : {-2.0f, 0.0f, 1.5f}) {  // the light moves along the wall
    FrameDescription f;
    f.view = wall_view();
    f.ambient = glm::vec3(0.25f);  // bright enough that the pre-baked term matters
    f.suns.push_back({glm::normalize(glm::vec3(0.3f, -0.5f, -1.0f)), glm::vec3(1.0f), 0.4f});
    f.lights.push_back(point_light({x, 1.8f, -1.8f}, 4.0f, 1.5f));
    grey_scene->append_draws(first.asset, glm::mat4(1.0f), f.opaque);
    if (!paint_instead) f.decals.push_back({decal_box({0.0f, 1.5f, -2.8f}, {0.0f, 0.0f, 1.0f}, 2.0f), 0, 1.0f});
    const FrameStats stats = decal_renderer.render(f, *grey_scene);
    EXPECT_EQ(stats.decals, paint_instead ? 0u : 1u);
    const HostImage with_decal = decal_renderer.read_output();
    f.decals.clear();
    decal_renderer.render(f, *grey_scene);
    const HostImage bare = decal_renderer.read_output();
    f.opaque.clear();
    painted_scene->append_draws(painted.asset, glm::mat4(1.0f), f.opaque);
    painted_renderer.render(f, *painted_scene);
    const HostImage reference = painted_renderer.read_output();
    for (float u = -0.85f; u <= 0.85f; u += 0.1f)
      for (float v = -0.85f; v <= 0.85f; v += 0.1f) {
        const std::size_t p = pixel_of(f.view, {u, 1.5f + v, -2.8f});
        worst = std::max(worst, channel_diff(with_decal, reference, p));
        changed += channel_diff(with_decal, bare, p) > 20 ? 1 : 0;
        ++checked;
      }
  }
  std::printf("%s (%s) vs painted wall (%s): worst channel difference %d / 255 over %d samples\n",
              paint_instead ? "painted wall" : "decal", decal_precision == GBufferPrecision::talk ? "talk" : "reference",
              painted_precision == GBufferPrecision::talk ? "talk" : "reference", worst, checked);
  if (!paint_instead) {
    EXPECT_EQ(changed, checked) << "the decal did not change the wall everywhere inside it";
  }
  return worst;
}

TEST_F(VulkanTest, SolidDecalIsLitExactlyLikeASurfaceOfItsColourUnderAMovingLight) {
  EXPECT_LE(decal_against_painted_wall(context(), GBufferPrecision::talk, GBufferPrecision::talk), 2);
}

// Issue 7's check against the reference mode: the talk's decal fix (RGBA8 accumulation and
// intensity, halved) is as close to the painted wall the reference mode renders (RGBA16F,
// unscaled, nothing packed) as the talk's own painted wall is, i.e. the fix adds no error of
// its own beyond the 8-bit packing; and the reference mode's decal matches its painted wall.
TEST_F(VulkanTest, SolidDecalMatchesThePaintedWallRenderedInTheReferenceMode) {
  const int packing = decal_against_painted_wall(context(), GBufferPrecision::talk, GBufferPrecision::reference, true);
  EXPECT_LE(decal_against_painted_wall(context(), GBufferPrecision::talk, GBufferPrecision::reference), packing + 1);
  EXPECT_LE(decal_against_painted_wall(context(), GBufferPrecision::reference, GBufferPrecision::reference), 1);
  EXPECT_LE(packing, 4) << "the talk's packing drifted from the reference";
}

// The shader's angle fade: a decal box pushed through the corner of a wall and a floor
// projects along -Z onto the wall; the floor, parallel to the projection, stays untouched.
TEST_F(VulkanTest, DecalFadesOnSurfacesParallelToItsProjection) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  renderer.set_decals(solid_decal_set({200, 30, 30, 255}));
  SceneAsset asset;
  const uint32_t mat = add_material(asset, matte(glm::vec3(0.6f)));
  add_box(asset, {6.0f, 3.0f, 0.2f}, glm::translate(glm::mat4(1.0f), {0.0f, 1.5f, -3.0f}), mat);
  add_plane(asset, 12.0f, glm::mat4(1.0f), mat);
  const auto scene = renderer.upload(asset);
  FrameDescription f;
  f.view = wall_view();
  f.ambient = glm::vec3(0.3f);
  scene->append_draws(asset, glm::mat4(1.0f), f.opaque);
  renderer.render(f, *scene);
  const HostImage bare = renderer.read_output();
  f.decals.push_back({decal_box({0.0f, 0.0f, -2.8f}, {0.0f, 0.0f, 1.0f}, 2.0f, 1.5f), 0, 1.0f});
  renderer.render(f, *scene);
  const HostImage with_decal = renderer.read_output();
  int wall_changed = 0, floor_changed = 0, samples = 0;
  for (float u = -0.8f; u <= 0.8f; u += 0.2f) {
    wall_changed += channel_diff(with_decal, bare, pixel_of(f.view, {u, 0.5f, -2.8f})) > 20 ? 1 : 0;
    floor_changed += channel_diff(with_decal, bare, pixel_of(f.view, {u, 0.0f, -2.5f})) > 0 ? 1 : 0;
    ++samples;
  }
  EXPECT_EQ(wall_changed, samples);
  EXPECT_EQ(floor_changed, 0) << "the decal stretched onto the floor";
}

// Weapon geometry: a 0.1 x 0.1 x 0.5 box held in front and to the right of the camera.
struct WeaponScene {
  SceneAsset asset;
  uint32_t wall_mesh = 0, crate_mesh = 0, gun_mesh = 0;
  WeaponScene() {
    const uint32_t grey = add_material(asset, matte(glm::vec3(0.6f)));
    const uint32_t metal = add_material(asset, matte(glm::vec3(0.3f, 0.32f, 0.35f)));
    wall_mesh = add_box(asset, {6.0f, 3.0f, 0.2f}, glm::translate(glm::mat4(1.0f), {0.0f, 1.5f, -3.0f}), grey);
    crate_mesh = add_box(asset, {0.3f, 0.3f, 0.3f}, glm::translate(glm::mat4(1.0f), {0.0f, 1.0f, -2.5f}), grey);
    gun_mesh = add_box(asset, {0.05f, 0.05f, 0.25f}, glm::mat4(1.0f), metal);
    asset.instances.pop_back();  // the gun is placed per frame, not by the scene
  }
};

// The gun in the camera's frame: right, down and forward of the eye.
const glm::mat4 kGunInCamera = glm::translate(glm::mat4(1.0f), {0.12f, -0.1f, -0.4f});

DrawPart gun_part(const GpuScene& scene, uint32_t mesh, const glm::mat4& camera_world) {
  DrawPart p;
  p.primitive = mesh;  // add_box makes one primitive per mesh, in mesh order
  p.material = scene.primitives()[mesh].material;
  p.world = p.prev_world = camera_world * kGunInCamera;
  return p;
}

glm::mat4 camera_at(glm::vec3 eye, glm::vec3 target) { return glm::inverse(glm::lookAt(eye, target, glm::vec3(0, 1, 0))); }

// "Rendered into first 5% of depth buffer range": the world never writes a stored depth below
// kWeaponDepthEnd, even right at its near plane, and the weapon never above it; pressed into
// a wall the weapon is whole (no clipping) and the wall behind it keeps world depths.
TEST_F(VulkanTest, WeaponOwnsTheFirstFivePercentOfDepthAndNeverClipsIntoAWall) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const WeaponScene s;
  const auto scene = renderer.upload(s.asset);
  auto frame = [&](glm::vec3 eye, bool with_gun) {
    FrameDescription f;
    const glm::mat4 cam = camera_at(eye, eye + glm::vec3(0.0f, 0.0f, -1.0f));
    f.view = make_view(cam, kFov, float(kW) / float(kH), 0.1f, 40.0f);
    f.ambient = glm::vec3(0.3f);
    scene->append_draws(s.asset, glm::mat4(1.0f), f.opaque);
    if (with_gun) f.weapon.push_back(gun_part(*scene, s.gun_mesh, cam));
    return f;
  };
  auto weapon_pixels = [&](glm::vec3 eye) {
    renderer.render(frame(eye, false), *scene);
    const std::vector<float> bare = renderer.read_depth();
    const FrameStats stats = renderer.render(frame(eye, true), *scene);
    EXPECT_TRUE(stats.pass("weapon") && stats.pass("weapon")->recorded);
    EXPECT_EQ(stats.weapon_draws, 1u);
    const std::vector<float> depth = renderer.read_depth();
    int gun = 0;
    for (std::size_t i = 0; i < depth.size(); ++i) {
      EXPECT_GE(bare[i], encoding::kWeaponDepthEnd) << "world depth below the split at pixel " << i;
      if (depth[i] != bare[i]) {
        ++gun;
        EXPECT_LT(depth[i], encoding::kWeaponDepthEnd) << "weapon depth above the split at pixel " << i;
      }
    }
    return gun;
  };
  const int free_standing = weapon_pixels({0.0f, 1.2f, 2.0f});
  // Pressed into the wall: the wall's front face 0.15 m ahead, the gun reaches 0.65 m.
  const int pressed = weapon_pixels({0.0f, 1.2f, -2.65f});
  EXPECT_GT(free_standing, 200);
  EXPECT_EQ(pressed, free_standing) << "the weapon lost pixels against the wall";
  // The crate's near corner a hair beyond the world's near plane still stores >= the split.
  renderer.render(frame({0.0f, 1.0f, -2.0995f}, false), *scene);
  const std::vector<float> close = renderer.read_depth();
  float nearest = 1.0f;
  for (float d : close) nearest = std::min(nearest, d);
  EXPECT_GE(nearest, encoding::kWeaponDepthEnd);
  EXPECT_LT(nearest, encoding::kWeaponDepthEnd + 0.01f);
}

// "Still reacts to lights": with the weapon's projection equal to the world's, the gun drawn
// by the weapon pass is lit exactly as the same box drawn as world geometry, by a spot light
// at the eye (the flashlight: the camera inside its volume) and a point light beside the gun
// (its volume re-tested in the weapon's depth range), shadows included.
TEST_F(VulkanTest, WeaponIsLitLikeTheSameGeometryInTheWorld) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const WeaponScene s;
  const auto scene = renderer.upload(s.asset);
  const glm::vec3 eye(0.0f, 1.2f, 0.5f);
  const glm::mat4 cam = camera_at(eye, eye + glm::vec3(0.0f, 0.0f, -1.0f));
  FrameDescription f;
  f.view = make_view(cam, kFov, float(kW) / float(kH), 0.1f, 40.0f);
  f.view.weapon_proj = f.view.proj;  // same projection: the two renders must agree
  f.view.prev_weapon_view_proj = f.view.prev_view_proj;
  f.ambient = glm::vec3(0.05f);
  scene->append_draws(s.asset, glm::mat4(1.0f), f.opaque);
  LocalLight flashlight;
  flashlight.type = LocalLightType::spot;
  flashlight.position = eye + glm::vec3(0.1f, -0.05f, 0.0f);
  flashlight.direction = {0.0f, 0.0f, -1.0f};
  flashlight.radius = 12.0f;
  flashlight.intensity = 2.0f;
  flashlight.outer_angle = 0.6f;
  flashlight.inner_angle = 0.4f;
  f.lights.push_back(flashlight);
  f.lights.push_back(point_light(eye + glm::vec3(0.35f, 0.1f, -0.5f), 0.6f, 3.0f));
  FrameDescription as_world = f;
  as_world.opaque.push_back(gun_part(*scene, s.gun_mesh, cam));
  f.weapon.push_back(gun_part(*scene, s.gun_mesh, cam));
  renderer.render(as_world, *scene);
  const HostImage world_image = renderer.read_output();
  const FrameStats stats = renderer.render(f, *scene);
  const HostImage weapon_image = renderer.read_output();
  EXPECT_EQ(stats.weapon_lights, 2u);
  const std::vector<float> depth = renderer.read_depth();
  int worst = 0, gun = 0;
  for (std::size_t i = 0; i < depth.size(); ++i) {
    if (!encoding::is_weapon_depth(depth[i])) continue;
    ++gun;
    worst = std::max(worst, channel_diff(world_image, weapon_image, i));
  }
  std::printf("weapon pass vs world pass over %d gun pixels: worst channel difference %d / 255\n", gun, worst);
  EXPECT_GT(gun, 200);
  EXPECT_LE(worst, 2);
  // Without the point light the gun is darker: it was lit, not just the flashlight.
  FrameDescription no_point = f;
  no_point.lights.pop_back();
  renderer.render(no_point, *scene);
  const HostImage dimmer = renderer.read_output();
  int brighter = 0;
  for (std::size_t i = 0; i < depth.size(); ++i)
    if (encoding::is_weapon_depth(depth[i]) && int(uint8_t(weapon_image.pixels[i * 4])) > int(uint8_t(dimmer.pixels[i * 4])) + 4)
      ++brighter;
  EXPECT_GT(brighter, gun / 4);
}

// The view-model moves with the camera: turning, the world streaks and the gun stays still
// (its motion vectors use its own projection, this frame's and last frame's).
TEST_F(VulkanTest, WeaponMotionVectorsFollowItsOwnProjection) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const WeaponScene s;
  const auto scene = renderer.upload(s.asset);
  const glm::vec3 eye(0.0f, 1.2f, 1.0f);
  const glm::mat4 prev_cam = camera_at(eye, eye + glm::vec3(0.0f, 0.0f, -1.0f));
  const glm::mat4 cam = glm::rotate(prev_cam, 0.03f, glm::vec3(0, 1, 0));  // turned left a little
  FrameDescription f;
  f.view = make_view(cam, kFov, float(kW) / float(kH), 0.1f, 40.0f);
  f.view.weapon_proj = perspective(0.8f, float(kW) / float(kH), kWeaponNear, kWeaponFar);  // its own FOV
  const View prev = make_view(prev_cam, kFov, float(kW) / float(kH), 0.1f, 40.0f);
  f.view.prev_view_proj = prev.proj * prev.view;
  f.view.prev_weapon_view_proj = f.view.weapon_proj * prev.view;
  f.ambient = glm::vec3(0.3f);
  scene->append_draws(s.asset, glm::mat4(1.0f), f.opaque);
  DrawPart gun = gun_part(*scene, s.gun_mesh, cam);
  gun.prev_world = prev_cam * kGunInCamera;
  f.weapon.push_back(gun);
  renderer.render(f, *scene);
  const HostImage rt2 = renderer.read_gbuffer(2);
  const std::vector<float> depth = renderer.read_depth();
  int gun_pixels = 0, gun_moving = 0, world_pixels = 0, world_moving = 0;
  for (std::size_t i = 0; i < depth.size(); ++i) {
    const int mx = int(uint8_t(rt2.pixels[i * 4])), my = int(uint8_t(rt2.pixels[i * 4 + 1]));
    const bool moving = std::abs(mx - 128) > 1 || std::abs(my - 128) > 1;
    if (encoding::is_weapon_depth(depth[i])) {
      ++gun_pixels;
      gun_moving += moving ? 1 : 0;
    } else if (depth[i] < 1.0f) {
      ++world_pixels;
      world_moving += moving ? 1 : 0;
    }
  }
  EXPECT_GT(gun_pixels, 100);
  EXPECT_EQ(gun_moving, 0);
  EXPECT_GT(world_moving, world_pixels * 9 / 10);
}

// Decals land on static surfaces only: not on objects flagged kDrawNoDecals (moving ones)
// nor on the weapon, even where the decal's box encloses them.
TEST_F(VulkanTest, DecalsSkipMovingObjectsAndTheWeapon) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  renderer.set_decals(solid_decal_set({220, 200, 20, 255}));
  const WeaponScene s;
  const auto scene = renderer.upload(s.asset);
  const glm::vec3 eye(0.0f, 1.0f, -1.2f);
  const glm::mat4 cam = camera_at(eye, {0.0f, 1.0f, -3.0f});
  FrameDescription f;
  f.view = make_view(cam, kFov, float(kW) / float(kH), 0.1f, 40.0f);
  f.ambient = glm::vec3(0.3f);
  scene->append_draws(s.asset, glm::mat4(1.0f), f.opaque);
  for (DrawPart& part : f.opaque)
    if (part.primitive == s.crate_mesh) part.flags |= kDrawNoDecals;  // the crate moves
  f.weapon.push_back(gun_part(*scene, s.gun_mesh, cam));
  renderer.render(f, *scene);
  const HostImage bare = renderer.read_output();
  // A deep box through the crate, onto the wall, and up to the eye (the gun is inside it too).
  f.decals.push_back({decal_box({0.0f, 1.0f, -2.0f}, {0.0f, 0.0f, 1.0f}, 2.5f, 2.2f), 0, 1.0f});
  const FrameStats stats = renderer.render(f, *scene);
  const HostImage with_decal = renderer.read_output();
  ASSERT_NE(stats.pass("decals"), nullptr);
  EXPECT_TRUE(stats.pass("decals")->recorded);
  const std::vector<float> depth = renderer.read_depth();
  const std::size_t crate = pixel_of(f.view, {0.0f, 1.0f, -2.2f});
  const std::size_t wall = pixel_of(f.view, {-0.9f, 1.6f, -2.8f});
  EXPECT_EQ(channel_diff(with_decal, bare, crate), 0) << "decal on the moving crate";
  EXPECT_GT(channel_diff(with_decal, bare, wall), 20) << "no decal on the wall";
  int gun = 0, gun_changed = 0;
  for (std::size_t i = 0; i < depth.size(); ++i)
    if (encoding::is_weapon_depth(depth[i])) {
      ++gun;
      gun_changed += channel_diff(with_decal, bare, i) > 0 ? 1 : 0;
    }
  EXPECT_GT(gun, 100);
  EXPECT_EQ(gun_changed, 0) << "decal on the weapon";
}

TEST_F(VulkanTest, FramesWithBadDecalsAreRejectedBeforeRecording) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const WallScene wall(glm::vec3(0.5f));
  const auto scene = renderer.upload(wall.asset);
  FrameDescription f;
  f.view = wall_view();
  scene->append_draws(wall.asset, glm::mat4(1.0f), f.opaque);
  f.decals.push_back({decal_box({0.0f, 1.5f, -2.8f}, {0.0f, 0.0f, 1.0f}, 1.0f), 0, 1.0f});
  try {
    renderer.render(f, *scene);
    ADD_FAILURE() << "a decal without a decal set was drawn";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("set_decals"), std::string::npos) << e.what();
  }
  renderer.set_decals(solid_decal_set({1, 2, 3, 255}));
  f.decals[0].material = 3;
  EXPECT_THROW(renderer.render(f, *scene), Error);
  f.decals[0].material = 0;
  f.decals[0].box[0] = glm::vec4(0.0f);  // zero width
  EXPECT_THROW(renderer.render(f, *scene), Error);
  f.decals[0].box = decal_box({0.0f, 1.5f, -2.8f}, {0.0f, 0.0f, 1.0f}, 1.0f);
  f.decals[0].opacity = std::nanf("");
  EXPECT_THROW(renderer.render(f, *scene), Error);
  f.decals[0].opacity = 1.0f;
  EXPECT_NO_THROW(renderer.render(f, *scene));  // nothing was lost: the renderer still works
  DecalSet empty;
  EXPECT_THROW(renderer.set_decals(empty), Error);
  DecalSet mismatched = solid_decal_set({1, 2, 3, 255});
  mismatched.size = 32;
  EXPECT_THROW(renderer.set_decals(mismatched), Error);
  EXPECT_NO_THROW(renderer.render(f, *scene));  // the old set is still in place
}

// Goldens: the four kinds of the level's decal set on a wall, lit like the wall by a point
// light moving along it; then the same kinds projected at growing angles to a wall (0, 40,
// 65 and 80 degrees: the last fades out, nothing stretches).
TEST_F(VulkanTest, EachDecalKindOnAWallUnderAMovingLightMatchesGoldens) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const DecalSet set = load_decal_set(render::asset_path("decals/decals.json"));
  ASSERT_EQ(set.kinds.size(), 4u);
  renderer.set_decals(set);
  const WallScene wall(glm::vec3(0.55f, 0.53f, 0.5f));
  const auto scene = renderer.upload(wall.asset);
  FrameDescription f;
  f.view = wall_view();
  f.ambient = glm::vec3(0.08f);
  scene->append_draws(wall.asset, glm::mat4(1.0f), f.opaque);
  for (uint32_t k = 0; k < 4; ++k)
    f.decals.push_back({decal_box({-2.4f + 1.6f * float(k), 1.5f, -2.8f}, {0.0f, 0.0f, 1.0f}, 1.3f), k, 1.0f});
  const char* names[] = {"decal_kinds_light_left", "decal_kinds_light_right"};
  const float xs[] = {-2.2f, 1.8f};
  HostImage frames[2];
  for (int i = 0; i < 2; ++i) {
    f.lights = {point_light({xs[i], 2.2f, -1.6f}, 4.0f, 0.9f)};
    const FrameStats stats = renderer.render(f, *scene);
    EXPECT_EQ(stats.decals, 4u);
    frames[i] = renderer.read_output();
    const auto r = testing::check_golden(names[i], frames[i]);
    EXPECT_TRUE(r.passed) << r.message;
  }
  // Lit like the wall: the poster's paper (kind 1) brightens with the light as the wall does.
  const std::size_t poster = pixel_of(f.view, {-0.8f, 1.0f, -2.8f}), wall_left = pixel_of(f.view, {-3.4f, 2.6f, -2.8f});
  EXPECT_GT(int(uint8_t(frames[0].pixels[wall_left * 4])), int(uint8_t(frames[1].pixels[wall_left * 4])) + 10);
  EXPECT_GT(int(uint8_t(frames[0].pixels[poster * 4 + 1])), int(uint8_t(frames[1].pixels[poster * 4 + 1])));

  f.decals.clear();
  const float angles[] = {0.0f, 40.0f, 65.0f, 80.0f};
  for (uint32_t k = 0; k < 4; ++k) {
    const float a = glm::radians(angles[k]);
    f.decals.push_back({decal_box({-2.4f + 1.6f * float(k), 1.5f, -2.8f}, {std::sin(a), 0.0f, std::cos(a)}, 1.2f, 1.0f),
                        k == 3 ? 1u : k, 1.0f});
  }
  f.lights = {point_light({0.0f, 2.2f, -1.5f}, 5.0f, 0.8f)};
  renderer.render(f, *scene);
  const HostImage grazing = renderer.read_output();
  const auto r = testing::check_golden("decal_grazing_angles", grazing);
  EXPECT_TRUE(r.passed) << r.message;
  f.decals.pop_back();  // the 80-degree poster fades out completely (its kind fades from 50 to 75)
  renderer.render(f, *scene);
  EXPECT_EQ(testing::compare_images(renderer.read_output(), grazing).max_error, 0.0);
}

// Golden: the player pressed into a wall (its face 0.3 m ahead, the gun reaches 0.65 m): the gun is whole, lit by
// the flashlight from the eye and a point light beside it, and the wall behind it by both.
TEST_F(VulkanTest, WeaponPressedIntoAWallLitByFlashlightAndPointLightMatchesGolden) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const WeaponScene s;
  const auto scene = renderer.upload(s.asset);
  const glm::vec3 eye(0.3f, 1.4f, -2.5f);
  const glm::mat4 cam = camera_at(eye, eye + glm::vec3(-0.15f, -0.05f, -1.0f));
  FrameDescription f;
  f.view = make_view(cam, kFov, float(kW) / float(kH), 0.1f, 40.0f);
  f.ambient = glm::vec3(0.04f);
  scene->append_draws(s.asset, glm::mat4(1.0f), f.opaque);
  f.weapon.push_back(gun_part(*scene, s.gun_mesh, cam));
  LocalLight flashlight;
  flashlight.type = LocalLightType::spot;
  flashlight.position = glm::vec3(cam * glm::vec4(0.15f, -0.12f, -0.1f, 1.0f));
  flashlight.direction = -glm::vec3(cam[2]);
  flashlight.radius = 10.0f;
  flashlight.intensity = 0.9f;
  flashlight.outer_angle = 0.7f;
  flashlight.inner_angle = 0.4f;
  f.lights.push_back(flashlight);
  f.lights.push_back(point_light(glm::vec3(cam * glm::vec4(-0.3f, 0.12f, -0.2f, 1.0f)), 1.5f, 1.2f));
  const FrameStats stats = renderer.render(f, *scene);
  EXPECT_EQ(stats.weapon_lights, 2u);
  const auto r = testing::check_golden("weapon_pressed_into_wall", renderer.read_output());
  EXPECT_TRUE(r.passed) << r.message;
}

}  // namespace
}  // namespace halogen::render
