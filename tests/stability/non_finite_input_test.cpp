// Stability, non-finite and absurd input at the file boundaries, followed onto frames
// (docs/STABILITY.md "Non-finite input"). In the reference precision (RT0 RGBA16F, RT1 RG32F)
// a NaN or an infinity that reached a render target would stay there, so the tests read both
// back and count them:
//   - Fox.glb with NaN and infinite vertex positions: the loader replaces them (with a warning
//     naming the file), the Fox walks and renders, no non-finite texel;
//   - a replay looking 1e30 radians in one tick and walking at 1e30: the reader warns (naming
//     the replay and the tick), the player clamps, the level's frame has no non-finite texel.
// (Scripts handing NaN to the engine are refused in the bindings: ScriptApi tests.)
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <gtest/gtest.h>

#include "fox_scene.h"
#include "halogen/render/error.h"
#include "halogen/render/image_error.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/sandbox/game.h"
#include "halogen/sandbox/level.h"
#include "halogen/sandbox/replay.h"
#include "halogen/testing/vulkan_test.h"
#include "stability_support.h"

namespace halogen::gameplay {
namespace {

using namespace stability;
using render::stability::non_finite_texels;

bool any_contains(const std::vector<std::string>& lines, const std::string& a, const std::string& b) {
  for (const std::string& l : lines)
    if (l.find(a) != std::string::npos && l.find(b) != std::string::npos) return true;
  return false;
}

class NonFiniteInput : public testing::VulkanTest {};

TEST_F(NonFiniteInput, NaNAndInfinitePositionsInAGltfAccessorAreReplacedAndTheFrameStaysFinite) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "halogen_non_finite_input_test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = patched_fox<glm::vec3>(dir / "nan_fox.glb", "POSITION", [](std::size_t v, glm::vec3 p) {
    if (v % 50 == 0) return glm::vec3(NAN, p.y, p.z);
    if (v % 50 == 25) return glm::vec3(p.x, INFINITY, -INFINITY);
    return p;
  });
  const render::SceneAsset original = with_floor(render::load_gltf(render::asset_path("gltf/Fox/Fox.glb")));
  // Strict mode (the default) refuses the file (the glTF-Validator's ACCESSOR_INVALID_FLOAT);
  // lenient mode repairs it, which is what this test pins.
  EXPECT_THROW(render::load_gltf(file.string()), render::Error);
  const render::SceneAsset broken = with_floor(render::load_gltf(file.string(), render::GltfOptions{true}));
  EXPECT_TRUE(any_contains(broken.warnings, file.string(), "non-finite vertex positions replaced"))
      << "the warning must name the file";
  for (const render::Vertex& v : broken.vertices) ASSERT_TRUE(std::isfinite(v.position.x + v.position.y + v.position.z));

  render::PipelineCache cache(context(), "");
  render::RendererDesc desc{kFoxW, kFoxH};
  desc.precision = render::GBufferPrecision::reference;
  render::DeferredRenderer renderer(context(), cache, desc);
  const auto scene = renderer.upload(original);
  const Posed good = pose(renderer, *scene, original, make_skinned_model(original, 0));
  const int good_non_finite = non_finite_texels(renderer);
  const Posed bad = pose(renderer, *scene, broken, make_skinned_model(broken, 0));
  const int bad_non_finite = non_finite_texels(renderer);
  int vertices_non_finite = 0;
  for (const render::Vertex& v : bad.vertices)
    vertices_non_finite += std::isfinite(v.position.x + v.position.y + v.position.z + v.normal.x) ? 0 : 1;
  const render::FlipResult f = render::flip(good.image, bad.image);
  std::printf("Fox with 70 NaN and infinite positions (of 1728): replaced by the origin with a warning; %d non-finite "
              "skinned vertices, %d non-finite texels in RT0 and RT1 (the intact Fox: %d); mean FLIP against the intact "
              "Fox %.4f (the replaced vertices pull their triangles to the Fox's origin)\n",
              vertices_non_finite, bad_non_finite, good_non_finite, f.mean);
  EXPECT_EQ(vertices_non_finite, 0);
  EXPECT_EQ(bad_non_finite, 0);
  EXPECT_EQ(good_non_finite, 0);
  EXPECT_EQ(bad.stats.skinned_draws, 1u) << "the broken Fox was not drawn";
  EXPECT_EQ(bad.vertices.size(), good.vertices.size());
  std::filesystem::remove_all(dir);
}

TEST_F(NonFiniteInput, AReplayLookingAndWalkingAbsurdlyFarIsClampedWithAWarningAndTheFrameStaysFinite) {
  sandbox::Replay wild;
  wild.level = "levels/industrial.json";
  for (int t = 0; t < 30; ++t) {
    PlayerInput in;
    in.move = {0.0f, 1.0f};
    if (t == 10) in.look_delta = {1e30f, -1e30f};
    if (t == 11) in.look_delta = {-4.0f, 0.5f};
    if (t == 12) in.move = {1e30f, -1e30f};
    if (t >= 13 && t < 16) in.look_delta = {5.0f, 0.0f};  // held: run-coded in the file
    wild.inputs.push_back(in);
  }
  const sandbox::Replay parsed = sandbox::parse_replay(sandbox::serialize_replay(wild), "wild.hreplay");
  ASSERT_EQ(parsed.warnings.size(), 1u);
  std::printf("replay warning: %s\n", parsed.warnings[0].c_str());
  EXPECT_TRUE(any_contains(parsed.warnings, "wild.hreplay", "5 ticks look further than pi"));
  EXPECT_TRUE(any_contains(parsed.warnings, "tick 11", "")) << "the first such tick is named";

  sandbox::Level level = sandbox::load_level(render::asset_path("levels/industrial.json"), 16.0f / 9.0f);
  render::PipelineCache cache(context(), "");
  render::RendererDesc desc{kFoxW, kFoxH};
  desc.precision = render::GBufferPrecision::reference;
  render::DeferredRenderer renderer(context(), cache, desc);
  const auto scene = renderer.upload(level.asset, &level.lightmaps);
  if (!level.decals.kinds.empty()) renderer.set_decals(level.decals);
  jobs::JobScheduler jobs(jobs::SchedulerConfig{.threads = 2});
  sandbox::Game game(std::move(level), jobs);
  const PlayerState start = game.player().state();
  render::FrameDescription frame;
  ASSERT_TRUE(jobs.run_main([&] {
                    for (const PlayerInput& in : parsed.inputs) game.tick(in);
                    game.extract_tick(16.0f / 9.0f, frame);
                  }).ok());
  const PlayerState& end = game.player().state();
  const glm::dmat4 eye = game.player().eye_transform();
  bool eye_finite = true;
  for (int c = 0; c < 4; ++c) eye_finite &= std::isfinite(eye[c].x + eye[c].y + eye[c].z + eye[c].w);
  renderer.render(frame, *scene);
  const int non_finite = non_finite_texels(renderer);
  std::printf("after the wild replay: walked %.2f m, yaw %.3f, pitch %.3f, eye finite %d, %d non-finite texels in RT0 and "
              "RT1\n",
              glm::distance(start.position, end.position), end.yaw, end.pitch, int(eye_finite), non_finite);
  EXPECT_TRUE(eye_finite);
  EXPECT_LE(std::abs(end.pitch), PlayerSettings{}.max_pitch);
  EXPECT_LT(glm::distance(start.position, end.position), 30 * 0.2f) << "walked faster than any tick allows";
  EXPECT_EQ(non_finite, 0);
}

}  // namespace
}  // namespace halogen::gameplay
