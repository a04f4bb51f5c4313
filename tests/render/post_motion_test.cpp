// Motion blur and depth of field on the device (issue 23, ctest label post): a still frame is
// the frame without motion blur, bit for bit; where only part of the frame moves, every pixel
// whose tile neighbourhood holds no motion above the threshold is untouched; the camera turning
// blurs the world and not a gun held still (the weapon's own vectors), and a swinging gun blurs
// while the still world does not. Depth of field: a band covering the visible depth records
// nothing; pixels in focus are untouched while those far out of it blur; a blurred near object
// spreads over the in-focus wall beside it (the near field), fading with the distance. The
// bloom of a moving glowing box is taken from the blurred image: it streaks.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "halogen/render/deferred_renderer.h"
#include "halogen/testing/golden.h"
#include "halogen/testing/vulkan_test.h"
#include "post_rig.h"

namespace halogen::render {
namespace {

using PostMotion = testing::VulkanTest;
using namespace post_testing;

constexpr uint32_t kW = 160, kH = 96;

PostProcess blur_on(PostProcess p = {}) {
  p.motion_blur.enabled = true;
  p.motion_blur.shutter = 1.0f;
  return p;
}

struct Rendered {
  HostImage output, motion;
  std::vector<float> depth;
  FrameStats stats;
};
Rendered render(Rig& rig, const FrameDescription& base, const PostProcess& post) {
  FrameDescription f = base;
  f.post = post;
  Capture c;
  c.output = c.depth = true;
  c.gbuffer[2] = true;
  FrameResult r = rig.renderer.finish(rig.renderer.submit(f, *rig.gpu, c));
  return {std::move(r.output), std::move(r.gbuffer[2]), std::move(r.depth), std::move(r.stats)};
}

// Per pixel: whether its 3x3 tile neighbourhood holds a half-velocity above the threshold (the
// post pass's test, from the frame's own RT2).
std::vector<uint8_t> moving_neighbourhoods(const HostImage& rt2, const PostProcess& post) {
  const int tile = encoding::kMotionTile;
  const int tw = (int(rt2.width) + tile - 1) / tile, th = (int(rt2.height) + tile - 1) / tile;
  std::vector<float> tile_max(std::size_t(tw) * th, 0.0f);
  for (int y = 0; y < int(rt2.height); ++y)
    for (int x = 0; x < int(rt2.width); ++x) {
      const std::size_t p = std::size_t(y) * rt2.width + x;
      const glm::vec2 e(float(channel(rt2, p, 0)) / 255.0f, float(channel(rt2, p, 1)) / 255.0f);
      const glm::vec2 v = encoding::blur_half_velocity(encoding::decode_motion(e), glm::vec2(rt2.width, rt2.height),
                                                       post.motion_blur.shutter);
      float& m = tile_max[std::size_t(y / tile) * tw + x / tile];
      m = std::max(m, glm::length(v));
    }
  std::vector<uint8_t> moving(std::size_t(rt2.width) * rt2.height, 0);
  for (int y = 0; y < int(rt2.height); ++y)
    for (int x = 0; x < int(rt2.width); ++x) {
      float m = 0.0f;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int tx = std::clamp(x / tile + dx, 0, tw - 1), ty = std::clamp(y / tile + dy, 0, th - 1);
          m = std::max(m, tile_max[std::size_t(ty) * tw + tx]);
        }
      // A margin of a percent around the threshold: the device's f16 tiles round the length.
      moving[std::size_t(y) * rt2.width + x] = m > post.motion_blur.threshold_px * 0.99f;
    }
  return moving;
}

int max_difference(const HostImage& a, const HostImage& b, std::size_t p) {
  int d = 0;
  for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(channel(a, p, c) - channel(b, p, c)));
  return d;
}

TEST_F(PostMotion, AStillFrameWithMotionBlurOnIsBitIdenticalToItOff) {
  Rig rig(context(), kW, kH);
  PostProcess tone;
  tone.tone = ToneCurve::reinhard;
  const Rendered off = render(rig, rig.scene.frame, tone);
  const Rendered on = render(rig, rig.scene.frame, blur_on(tone));
  EXPECT_EQ(on.output.pixels, off.output.pixels);
  // Nothing moves: the tile passes are not even added, the post pass is the one without blur.
  EXPECT_EQ(on.stats.pass("motion_tiles"), nullptr);
  EXPECT_EQ(on.stats.pass("motion_neighbors"), nullptr);
  // Motion blur alone on a still frame: the output pass draws, as with everything off.
  const Rendered plain = render(rig, rig.scene.frame, PostProcess{});
  const Rendered alone = render(rig, rig.scene.frame, blur_on());
  EXPECT_EQ(alone.output.pixels, plain.output.pixels);
  EXPECT_FALSE(alone.stats.pass("post")->recorded);
  EXPECT_TRUE(alone.stats.pass("output")->recorded);
}

TEST_F(PostMotion, OnlyTheTilesAroundAMovingBoxChangeAndTheTilePassesAreTimed) {
  Rig rig(context(), kW, kH);
  FrameDescription f = rig.scene.frame;
  // The glowing box (the last part) moved 0.25 m to the left since last frame.
  DrawPart& box = f.opaque.back();
  box.prev_world = glm::translate(glm::mat4(1.0f), glm::vec3(0.25f, 0.0f, 0.0f)) * box.world;
  PostProcess tone;
  tone.tone = ToneCurve::reinhard;
  const Rendered off = render(rig, f, tone);
  const Rendered on = render(rig, f, blur_on(tone));
  for (const char* pass : {"motion_tiles", "motion_neighbors"}) {
    ASSERT_NE(on.stats.pass(pass), nullptr) << pass;
    EXPECT_TRUE(on.stats.pass(pass)->recorded) << pass;
    if (context().info().timestamps) {
      EXPECT_TRUE(on.stats.pass(pass)->timed) << pass;
    }
  }
  const std::vector<uint8_t> moving = moving_neighbourhoods(on.motion, blur_on());
  std::size_t still = 0, moving_pixels = 0, changed = 0;
  for (std::size_t p = 0; p < moving.size(); ++p) {
    if (!moving[p]) {
      ++still;
      ASSERT_EQ(max_difference(on.output, off.output, p), 0) << "pixel " << p << " of a still neighbourhood changed";
      continue;
    }
    ++moving_pixels;
    changed += max_difference(on.output, off.output, p) > 2;
  }
  EXPECT_GT(still, moving.size() / 2);
  EXPECT_GT(moving_pixels, 100u);
  EXPECT_GT(changed, 20u);
  std::printf("still pixels %zu (untouched), in moving neighbourhoods %zu, of which %zu changed by more than 2/255\n", still,
              moving_pixels, changed);
}

// The weapon: a box 0.4 m in front of the camera, drawn with the weapon projection.
void add_gun(Rig& rig, FrameDescription& f) {
  const glm::mat4 camera_world = glm::inverse(f.view.view);
  DrawPart gun = f.opaque.back();
  gun.world = camera_world * glm::translate(glm::mat4(1.0f), glm::vec3(0.12f, -0.08f, -0.4f)) *
              glm::scale(glm::mat4(1.0f), glm::vec3(0.15f, 0.15f, 0.6f));
  gun.prev_world = gun.world;
  gun.material = 0;  // grey
  f.weapon.push_back(gun);
  (void)rig;
}

TEST_F(PostMotion, TheCameraTurningBlursTheWorldButNotAGunHeldStill) {
  Rig rig(context(), kW, kH);
  FrameDescription f = rig.scene.frame;
  add_gun(rig, f);
  // Last frame the camera looked 5 degrees to the left (about 9 pixels here); the gun turned
  // with it (its previous weapon view-projection is this frame's: its own vectors are zero).
  f.view.prev_view_proj =
      f.view.proj * glm::rotate(glm::mat4(1.0f), glm::radians(-5.0f), glm::vec3(0.0f, 1.0f, 0.0f)) * f.view.view;
  f.view.prev_weapon_view_proj = f.view.weapon_proj * f.view.view;
  const Rendered off = render(rig, f, PostProcess{});
  const Rendered on = render(rig, f, blur_on());
  std::size_t gun = 0, world_changed = 0;
  int gun_worst = 0;
  for (std::size_t p = 0; p < on.depth.size(); ++p) {
    if (on.depth[p] < encoding::kWeaponDepthEnd) {
      ++gun;
      gun_worst = std::max(gun_worst, max_difference(on.output, off.output, p));
    } else {
      world_changed += max_difference(on.output, off.output, p) > 2;
    }
  }
  EXPECT_GT(gun, 300u);
  // The gun's pixels keep their own colour: no world pixel blurs over it (it is in front), and
  // its own velocity is zero (only the gather's rounding is left).
  EXPECT_LE(gun_worst, 1);
  EXPECT_GT(world_changed, 400u);
  std::printf("gun pixels %zu, worst change %d/255; world pixels changed by more than 2/255: %zu\n", gun, gun_worst,
              world_changed);
}

TEST_F(PostMotion, ASwingingGunBlursWithItsOwnVectorsWhileTheStillWorldStaysSharp) {
  Rig rig(context(), kW, kH);
  FrameDescription f = rig.scene.frame;
  add_gun(rig, f);
  // The camera still, the gun 3 cm lower last frame (in its own projection).
  f.view.prev_weapon_view_proj =
      f.view.weapon_proj * glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, -0.03f, 0.0f)) * f.view.view;
  PostProcess tone;
  tone.tone = ToneCurve::reinhard;
  const Rendered off = render(rig, f, tone);
  const Rendered on = render(rig, f, blur_on(tone));
  const std::vector<uint8_t> moving = moving_neighbourhoods(on.motion, blur_on());
  std::size_t gun_moving = 0, changed = 0, still = 0;
  for (std::size_t p = 0; p < on.depth.size(); ++p) {
    if (!moving[p]) {
      ++still;
      ASSERT_EQ(max_difference(on.output, off.output, p), 0) << p;
    }
    if (on.depth[p] < encoding::kWeaponDepthEnd) gun_moving += moving[p];
    changed += max_difference(on.output, off.output, p) > 2;
  }
  EXPECT_GT(gun_moving, 300u);  // the gun's own vectors put its tiles in motion
  EXPECT_GT(changed, 50u);
  EXPECT_GT(still, on.depth.size() / 4);
}

double linear_green(const HostImage& image, std::size_t p) { return encoding::srgb_decode(float(channel(image, p, 1)) / 255.0f); }

// With a threshold of 0 the bloom is linear in its source, so what it adds to the moving frame
// minus what it adds to the still one is the bloom of (blurred - unblurred): zero if the bloom
// read RT0 (the frame before the blur), the streak's bloom when it reads the blurred image. The
// reference precision and a low exposure keep every pixel below the display's clamp.
TEST_F(PostMotion, TheBloomOfAMovingGlowingBoxIsTakenFromTheBlurredImage) {
  Rig rig(context(), kW, kH, 2, GBufferPrecision::reference);
  PostProcess bloom;
  bloom.exposure = 0.15f;
  bloom.bloom.enabled = true;
  bloom.bloom.threshold = 0.0f;
  bloom.bloom.knee = 0.0f;
  bloom.bloom.levels = 2;
  bloom.bloom.intensity = 2.0f;
  PostProcess plain;
  plain.exposure = bloom.exposure;
  const FrameDescription still = rig.scene.frame;
  FrameDescription moving = still;
  DrawPart& box = moving.opaque.back();  // the glowing box, 1 m to the right since last frame
  box.prev_world = glm::translate(glm::mat4(1.0f), glm::vec3(-1.0f, 0.0f, 0.0f)) * box.world;
  const Rendered a = render(rig, moving, blur_on(bloom)), b = render(rig, moving, blur_on(plain));
  const Rendered c = render(rig, still, bloom), d = render(rig, still, plain);
  std::size_t streak = 0, saturated = 0;
  double in_streak = 0.0, elsewhere = 0.0;
  for (std::size_t p = 0; p < std::size_t(kW) * kH; ++p) {
    for (const Rendered* r : {&a, &b, &c, &d}) saturated += channel(r->output, p, 1) == 255;
    const double delta = std::abs((linear_green(a.output, p) - linear_green(b.output, p)) -
                                  (linear_green(c.output, p) - linear_green(d.output, p)));
    // The streak: where the blur changed the frame.
    if (channel(b.output, p, 1) != channel(d.output, p, 1)) {
      ++streak;
      in_streak += delta;
    } else {
      elsewhere += delta;
    }
  }
  ASSERT_EQ(saturated, 0u);
  ASSERT_GT(streak, 50u);
  in_streak /= double(streak);
  elsewhere /= double(std::size_t(kW) * kH - streak);
  std::printf("bloom of (blurred - unblurred): mean %.5f over the %zu streak pixels, %.5f elsewhere (linear)\n", in_streak,
              streak, elsewhere);
  // The streak's own bloom: 0.046 measured; with the bloom reading RT0 (tried by hand) the
  // rounding of the four images leaves 0.0021 there, and nothing elsewhere.
  EXPECT_GT(in_streak, 0.01);
  EXPECT_GT(in_streak, 4.0 * elsewhere);
  std::size_t blur_at = 0, bloom_at = 0;
  for (std::size_t i = 0; i < a.stats.passes.size(); ++i) {
    if (a.stats.passes[i].name == "motion_blur") blur_at = i + 1;
    if (a.stats.passes[i].name == "bloom_down_1") bloom_at = i + 1;
  }
  EXPECT_GT(blur_at, 0u);
  EXPECT_GT(bloom_at, blur_at);
}

TEST_F(PostMotion, CameraTurningPastAMovingBoxAndAStillGunMatchesGolden) {
  Rig rig(context(), 320, 180);
  FrameDescription f = rig.scene.frame;
  add_gun(rig, f);
  f.view.prev_view_proj =
      f.view.proj * glm::rotate(glm::mat4(1.0f), glm::radians(-4.0f), glm::vec3(0.0f, 1.0f, 0.0f)) * f.view.view;
  f.view.prev_weapon_view_proj = f.view.weapon_proj * f.view.view;
  DrawPart& box = f.opaque.back();
  box.prev_world = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, -0.2f, 0.0f)) * box.world;
  PostProcess post = blur_on();
  post.tone = ToneCurve::reinhard;
  post.frame_index = 3;  // the gather's jitter
  const testing::CompareReport r = testing::check_golden("post_motion_blur", render(rig, f, post).output);
  EXPECT_TRUE(r.passed) << r.message;
}

using PostDof = testing::VulkanTest;

PostProcess dof_on(float focus, float range) {
  PostProcess p;
  p.tone = ToneCurve::reinhard;
  p.dof.enabled = true;
  p.dof.focus_distance = focus;
  p.dof.focus_range = range;
  p.dof.transition = 6.0f;
  p.dof.max_radius_px = 8.0f;
  return p;
}

TEST_F(PostDof, ABandCoveringTheVisibleDepthRecordsNothingAndChangesNoPixel) {
  Rig rig(context(), kW, kH);
  PostProcess off;
  off.tone = ToneCurve::reinhard;
  const Rendered plain = render(rig, rig.scene.frame, off);
  const Rendered covered = render(rig, rig.scene.frame, dof_on(50.0f, 100.0f));  // 0 .. 100 m: near to far plane
  EXPECT_EQ(covered.stats.pass("dof_prepare"), nullptr);
  EXPECT_EQ(covered.output.pixels, plain.output.pixels);
}

TEST_F(PostDof, PixelsInFocusAreUntouchedAndThoseFarOutOfItBlur) {
  Rig rig(context(), kW, kH);
  PostProcess off;
  off.tone = ToneCurve::reinhard;
  const PostProcess post = dof_on(3.5f, 2.0f);  // sharp from 2.5 to 4.5 m, fully blurred 6 m beyond
  const Rendered plain = render(rig, rig.scene.frame, off);
  const Rendered dof = render(rig, rig.scene.frame, post);
  for (const char* pass : {"dof_prepare", "dof_gather"}) {
    ASSERT_NE(dof.stats.pass(pass), nullptr) << pass;
    EXPECT_TRUE(dof.stats.pass(pass)->recorded) << pass;
  }
  const glm::mat4 inv_proj = glm::inverse(rig.scene.frame.view.proj);
  std::size_t sharp = 0, blurred = 0, changed = 0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      const std::size_t p = std::size_t(y) * kW + x;
      float z = rig.scene.frame.view.zfar;
      if (dof.depth[p] < 1.0f) {
        const glm::vec2 uv((float(x) + 0.5f) / float(kW), (float(y) + 0.5f) / float(kH));
        z = -encoding::view_position_from_depth(inv_proj, uv, encoding::world_depth_from_stored(dof.depth[p])).z;
      }
      const float coc = encoding::dof_coc(z, post.dof.focus_distance, post.dof.focus_range, post.dof.transition,
                                          post.dof.max_radius_px);
      if (std::abs(coc) < 0.4f) {  // in focus, with a margin for the device's arithmetic
        ++sharp;
        ASSERT_EQ(max_difference(dof.output, plain.output, p), 0) << "pixel " << p << " in focus changed";
      } else if (std::abs(coc) >= post.dof.max_radius_px) {
        ++blurred;
        changed += max_difference(dof.output, plain.output, p) > 0;
      }
    }
  EXPECT_GT(sharp, 500u);
  EXPECT_GT(blurred, 2000u);
  EXPECT_GT(changed, blurred / 10);
  std::printf("in focus %zu (untouched), fully blurred %zu, of which %zu changed\n", sharp, blurred, changed);
}

TEST_F(PostDof, FocusOnTheNearBoxMatchesGolden) {
  Rig rig(context(), 320, 180);
  const testing::CompareReport r = testing::check_golden("post_dof", render(rig, rig.scene.frame, dof_on(3.5f, 2.0f)).output);
  EXPECT_TRUE(r.passed) << r.message;
}

// A white box 1 m from the eye before a dark wall 4 m away (the test's band keeps the wall in
// focus and blurs the box by the full 8 pixels); without motion.
struct NearBoxScene {
  SceneAsset asset;
  FrameDescription frame;
  NearBoxScene() {
    MaterialAsset dark, white;
    dark.base_color = glm::vec4(0.1f, 0.1f, 0.1f, 1.0f);
    white.base_color = glm::vec4(0.9f, 0.9f, 0.9f, 1.0f);
    dark.metallic = white.metallic = 0.0f;
    dark.roughness = white.roughness = 0.9f;
    const uint32_t d = add_material(asset, dark), w = add_material(asset, white);
    add_plane(asset, 20.0f, glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.0f, -4.0f)), glm::radians(90.0f),
                                        glm::vec3(1.0f, 0.0f, 0.0f)), d);
    add_box(asset, glm::vec3(0.08f), glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.0f, -1.0f)), w);
    frame.view = make_view(glm::mat4(1.0f), 0.9f, float(kW) / float(kH), 0.1f, 100.0f);
    append_asset_draws(asset, glm::mat4(1.0f), frame.opaque);
    frame.ambient = glm::vec3(0.8f);
  }
};

TEST_F(PostDof, ABlurredNearObjectSpreadsOverTheInFocusBackgroundBehindItsEdge) {
  Rig rig(context(), kW, kH);
  const NearBoxScene scene;
  const auto gpu = rig.renderer.upload(scene.asset);
  auto draw = [&](const PostProcess& post, bool near_field) {
    rig.renderer.settings().dof_near_field = near_field;
    FrameDescription f = scene.frame;
    f.post = post;
    Capture c;
    c.output = c.depth = true;
    FrameResult r = rig.renderer.finish(rig.renderer.submit(f, *gpu, c));
    return Rendered{std::move(r.output), {}, std::move(r.depth), std::move(r.stats)};
  };
  PostProcess off;
  off.tone = ToneCurve::reinhard;
  PostProcess post = dof_on(4.0f, 1.0f);  // the wall in focus, the box 2.5 m before the band
  post.dof.transition = 2.0f;             // so the box's circle is the full 8 pixels
  const Rendered plain = draw(off, true), spread = draw(post, true), gathered = draw(post, false);
  ASSERT_NE(spread.stats.pass("dof_near_dilate"), nullptr);
  EXPECT_TRUE(spread.stats.pass("dof_near_dilate")->recorded);
  EXPECT_EQ(gathered.stats.pass("dof_near_tiles"), nullptr);
  // View depths: the box is nearer than 2 m, the wall 4 m away.
  const glm::mat4 inv_proj = glm::inverse(scene.frame.view.proj);
  std::vector<float> z(std::size_t(kW) * kH);
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      const std::size_t p = std::size_t(y) * kW + x;
      const glm::vec2 uv((float(x) + 0.5f) / float(kW), (float(y) + 0.5f) / float(kH));
      z[p] = -encoding::view_position_from_depth(inv_proj, uv, encoding::world_depth_from_stored(plain.depth[p])).z;
    }
  double near_edge_gain = 0.0, outer_gain = 0.0;
  std::size_t near_edge = 0, outer = 0, beyond = 0, box = 0;
  for (int y = 0; y < int(kH); ++y)
    for (int x = 0; x < int(kW); ++x) {
      const std::size_t p = std::size_t(y) * kW + x;
      if (z[p] < 2.0f) {
        ++box;
        continue;
      }
      // A wall pixel: in focus, so the gather by its own circle leaves it as it is.
      ASSERT_EQ(max_difference(gathered.output, plain.output, p), 0) << "wall pixel " << p << " changed without the near field";
      float d2 = 1e9f;
      for (int qy = std::max(0, y - 14); qy <= std::min(int(kH) - 1, y + 14); ++qy)
        for (int qx = std::max(0, x - 14); qx <= std::min(int(kW) - 1, x + 14); ++qx)
          if (z[std::size_t(qy) * kW + qx] < 2.0f) d2 = std::min(d2, float((qx - x) * (qx - x) + (qy - y) * (qy - y)));
      const float d = std::sqrt(d2);
      const double gain = double(channel(spread.output, p, 1)) - double(channel(plain.output, p, 1));
      if (d <= 3.0f) {
        near_edge_gain += gain;
        ++near_edge;
      } else if (d >= 6.0f && d <= 9.0f) {
        outer_gain += gain;
        ++outer;
      } else if (d > 13.0f) {
        ++beyond;
        ASSERT_EQ(max_difference(spread.output, plain.output, p), 0) << "wall pixel " << p << " beyond the box's circles changed";
      }
    }
  ASSERT_GT(box, 20u);
  ASSERT_GT(near_edge, 20u);
  ASSERT_GT(outer, 20u);
  EXPECT_GT(beyond, 1000u);
  near_edge_gain /= double(near_edge);
  outer_gain /= double(outer);
  std::printf("box %zu px; wall brightened by %.1f/255 within 3 px of its edge, %.1f/255 6..9 px out; %zu px beyond 13 px "
              "untouched\n", box, near_edge_gain, outer_gain, beyond);
  EXPECT_GT(near_edge_gain, 20.0);              // the white box's blur covers the wall next to it
  EXPECT_GT(near_edge_gain, 3.0 * outer_gain);  // fading with the distance from the edge
  EXPECT_GT(outer_gain, 1.0);                   // and reaching out to the circle's 8 pixels
}

}  // namespace
}  // namespace halogen::render
