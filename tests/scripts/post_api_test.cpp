// halogen.get_post and halogen.set_post (issue 23): a script animates the level's
// post-processing, a wrong field changes nothing and names itself, a level without post-
// processing says so, and extraction bakes the script's curves into the frame's LUTs.
#include <gtest/gtest.h>

#include "halogen/gameplay/extraction.h"
#include "halogen/render/post.h"
#include "halogen/spu_jobs/scheduler.h"
#include "script_world.h"

namespace halogen::scripts {
namespace {

using gameplay::PostProcessComponent;
using testing::expect_no_errors;
using testing::ScriptWorld;
using testing::TempDir;

ecs::Entity add_post(ScriptWorld& w) {
  PostProcessComponent pc;
  pc.post.tone = render::ToneCurve::reinhard;
  pc.post.color.enabled = true;
  const ecs::Entity e = w.registry.create();
  w.registry.emplace<PostProcessComponent>(e, pc);
  return e;
}

TEST(ScriptPost, AScriptAnimatesExposureAndTheCurvesAndExtractionBakesThemIntoTheLuts) {
  TempDir dir;
  ScriptWorld w;
  const ecs::Entity post = add_post(w);
  w.host().add_level_script(dir.write("grade.lua", R"(
    function on_update(dt)
      local p = halogen.get_post()
      halogen.set_post({ exposure = p.exposure + 0.5, bloom = { enabled = true, intensity = 0.7 },
                         color = { far = { shadows = { r = 0, g = 0, b = 0.2 }, contrast = 1.1 }, far_depth = 30 },
                         grain = { enabled = true }, motion_blur = { enabled = true, shutter = 0.25 },
                         dof = { enabled = true, focus_distance = 12 }, lens = { enabled = true, ghosts = 3 } })
      halogen.log("post", p.tone, p.exposure, p.color.enabled, p.color.near.contrast)
    end)"));
  w.tick(2);
  expect_no_errors(w.host());
  EXPECT_EQ(w.logged("post reinhard 1.0 true 1.0").size(), 1u) << (w.log.empty() ? "" : w.log[0]);
  EXPECT_EQ(w.logged("post reinhard 1.5 true 1.0").size(), 1u);
  const render::PostProcess& p = w.registry.get<PostProcessComponent>(post).post;
  EXPECT_EQ(p.exposure, 2.0f);
  EXPECT_TRUE(p.bloom.enabled);
  EXPECT_EQ(p.bloom.intensity, 0.7f);
  EXPECT_EQ(p.color.far_grade.shadows, glm::vec3(0.0f, 0.0f, 0.2f));
  EXPECT_EQ(p.color.far_grade.contrast, 1.1f);
  EXPECT_EQ(p.color.far_depth, 30.0f);
  EXPECT_TRUE(p.grain.enabled);
  EXPECT_EQ(p.motion_blur.shutter, 0.25f);
  EXPECT_TRUE(p.dof.enabled);
  EXPECT_EQ(p.dof.focus_distance, 12.0f);
  EXPECT_TRUE(p.lens.enabled);
  EXPECT_EQ(p.lens.ghosts, 3u);
  // The next frame's LUTs are the script's curves.
  jobs::JobScheduler scheduler;
  gameplay::FrameExtractor extractor;
  render::FrameDescription frame;
  gameplay::ExtractionStats stats;
  ASSERT_TRUE(scheduler.run_main([&] { extractor.extract(scheduler, w.registry, {}, {}, frame, stats); }).ok());
  render::ColorCorrection expected = p.color;
  render::bake_color_luts(expected);
  EXPECT_EQ(frame.post.exposure, 2.0f);
  EXPECT_EQ(frame.post.color.far_lut, expected.far_lut);
  EXPECT_NE(frame.post.color.far_lut, frame.post.color.near_lut);
}

TEST(ScriptPost, AWrongFieldOrValueChangesNothingAndNamesItself) {
  TempDir dir;
  ScriptWorld w;
  const ecs::Entity post = add_post(w);
  w.host().add_level_script(dir.write("typo.lua", R"(
    function on_spawn()
      local ok, err = pcall(halogen.set_post, { exposure = 3, bloom = { intensty = 1 } })
      halogen.log("typo", ok, err)
      ok, err = pcall(halogen.set_post, { exposure = 3, color = { near_depth = 50, far_depth = 10 } })
      halogen.log("depths", ok, err)
      ok, err = pcall(halogen.set_post, { tone = "filmic" })
      halogen.log("tone", ok, err)
      ok, err = pcall(halogen.set_post, { color = { near = { midtones = { r = 0 } } } })
      halogen.log("gamma", ok, err)
    end)"));
  w.tick();
  expect_no_errors(w.host());
  ASSERT_EQ(w.logged("typo false").size(), 1u);
  EXPECT_NE(w.logged("typo false")[0].find("bloom: unknown field 'intensty'"), std::string::npos) << w.logged("typo")[0];
  EXPECT_NE(w.logged("depths false")[0].find("near_depth < far_depth"), std::string::npos) << w.logged("depths")[0];
  EXPECT_NE(w.logged("tone false")[0].find("\"filmic\""), std::string::npos);
  EXPECT_NE(w.logged("gamma false")[0].find("post.color.near.midtones"), std::string::npos);
  EXPECT_EQ(w.registry.get<PostProcessComponent>(post).post.exposure, 1.0f);  // nothing applied
}

TEST(ScriptPost, ALevelWithoutPostProcessingSaysSo) {
  TempDir dir;
  ScriptWorld w;
  w.host().add_level_script(dir.write("none.lua", R"(
    function on_spawn()
      local ok, err = pcall(halogen.get_post)
      halogen.log("none", ok, err)
    end)"));
  w.tick();
  expect_no_errors(w.host());
  ASSERT_EQ(w.logged("none false").size(), 1u);
  EXPECT_NE(w.logged("none false")[0].find("the level has no post-processing"), std::string::npos);
}

}  // namespace
}  // namespace halogen::scripts
