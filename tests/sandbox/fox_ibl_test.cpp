// A Fox walking from a red-lit into a blue-lit probe region (issue 21, label `ibl`): the sandbox
// level's probes recoloured, red west of x = 0 and blue east of it, and the courtyard Fox on its
// path from x = -10 to 10; the light its IBL gives a surface facing the camera changes from red
// to blue without a step between ticks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "halogen/ecs/view.h"
#include "halogen/gameplay/components.h"
#include "halogen/render/sh.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/sandbox/game.h"
#include "halogen/sandbox/level.h"

namespace halogen::sandbox {
namespace {

TEST(FoxIbl, TheCourtyardFoxWalksFromRedIntoBlueProbeLightWithoutAStep) {
  jobs::JobScheduler jobs(jobs::SchedulerConfig{});
  Game game(load_level(render::asset_path("levels/industrial.json"), 16.0f / 9.0f), jobs);
  ecs::Registry& r = *game.level().registry;
  r.view<gameplay::ProbeComponent>().each([](gameplay::ProbeComponent& p) {
    p.baked = true;
    p.sh = render::sh_constant(p.position.x < 0.0 ? glm::vec3(0.8f, 0.1f, 0.1f) : glm::vec3(0.1f, 0.1f, 0.8f)).c;
  });
  ecs::Entity fox = ecs::null_entity;
  r.view<const gameplay::NameComponent>().each([&](ecs::Entity e, const gameplay::NameComponent& n) {
    if (n.name == "fox_courtyard") fox = e;
  });
  ASSERT_NE(fox, ecs::null_entity);
  // Watching the courtyard from its far side, still: the view's rotation never changes.
  game.place_player(glm::vec3(0.0f, 0.0f, 22.0f), 0.0f, -0.12f);
  glm::vec3 first(-1.0f), last(0.0f);
  float worst = 0.0f;
  double first_x = 0.0, last_x = 0.0;
  int frames = 0;
  const jobs::JobStatus status = jobs.run_main([&] {
    for (int tick = 0; tick < 1080; ++tick) {  // 18 s at 1.1 m/s: the path's first 20 m
      game.tick(gameplay::PlayerInput{});
      game.place_player(glm::vec3(0.0f, 0.0f, 22.0f), 0.0f, -0.12f);
      render::FrameDescription frame;
      game.extract_tick(16.0f / 9.0f, frame);
      // The Fox's skinned parts, nearest its position.
      const glm::dvec3 at = r.get<gameplay::Transform>(fox).position;
      int32_t map = render::kNoIbl;
      double best = 1e9;
      for (const render::DrawPart& p : frame.opaque) {
        if (p.skinned_vertex_offset < 0 || p.ibl == render::kNoIbl) continue;
        const double d = glm::length(glm::dvec3(glm::vec3(p.world[3])) + frame.origin - at);
        if (d < best) best = d, map = p.ibl;
      }
      if (map == render::kNoIbl || best > 1.0) continue;  // not in view this tick
      const glm::vec3 c = render::sh_cosine_mean(frame.ibl_sh[std::size_t(map)], glm::vec3(0, 0, 1));
      if (first.r < 0.0f) first = c, first_x = at.x;
      else worst = std::max(worst, glm::length(c - last));
      last = c, last_x = at.x;
      ++frames;
    }
  });
  ASSERT_TRUE(status.ok()) << status.message;
  std::printf("%d frames, x %.2f to %.2f, light (%.3f %.3f %.3f) to (%.3f %.3f %.3f), largest step %.4f\n", frames,
              first_x, last_x, first.r, first.g, first.b, last.r, last.g, last.b, worst);
  ASSERT_GT(frames, 900) << "the Fox was out of view";
  EXPECT_LT(first_x, -8.0);
  EXPECT_GT(last_x, 8.0);
  EXPECT_GT(first.r, 3.0f * first.b) << "at x " << first_x;
  EXPECT_GT(last.b, 3.0f * last.r) << "at x " << last_x;
  // Red to blue is a change of |(0.7, 0, -0.7)|; at 1.8 cm a tick across probes 4 m apart, no
  // tick may change it by more than 2 % (measured: 1.55 %).
  EXPECT_LT(worst, 0.02f * glm::length(glm::vec3(0.7f, 0.0f, -0.7f))) << "a step of " << worst;
}

}  // namespace
}  // namespace halogen::sandbox
