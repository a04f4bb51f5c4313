// See game.h.
#include "halogen/sandbox/game.h"

#include <stdexcept>

#include "halogen/ecs/system_context.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/path_follower.h"
#include "halogen/gameplay/transform_system.h"

namespace halogen::sandbox {

void add_decal_lifetime_system(ecs::Scheduler& scheduler, float tick_seconds) {
  scheduler.add_system("decal_lifetimes", ecs::Access().write<gameplay::DecalComponent>(),
                       [tick_seconds](ecs::SystemContext& ctx) {
                         ctx.view<gameplay::DecalComponent>().each([&](ecs::Entity e, const gameplay::DecalComponent&) {
                           gameplay::DecalComponent& d = ctx.write<gameplay::DecalComponent>(e);
                           d.age += tick_seconds;
                           if (d.lifetime > 0.0f && d.age >= d.lifetime) ctx.commands().destroy(e);
                         });
                       });
}

Game::Game(Level level, jobs::JobScheduler& jobs, double tick_seconds)
    : level_(std::move(level)), jobs_(jobs), executor_(jobs), clock_(tick_seconds) {
  const auto dt = static_cast<float>(tick_seconds);
  // Registration order is the order of conflicting systems: movers before transforms.
  gameplay::add_path_follower_system(systems_, dt);
  add_decal_lifetime_system(systems_, dt);
  gameplay::add_transform_system(systems_);
}

uint32_t Game::advance(double frame_seconds) {
  const uint32_t n = clock_.advance(frame_seconds);
  for (uint32_t i = 0; i < n; ++i) tick();
  return n;
}

void Game::tick() {
  events_.advance();
  const ecs::FrameResult result = systems_.run_frame(*level_.registry, executor_);
  (void)result;
  level_.registry->advance_frame();
  ++ticks_;
}

void Game::extract(float aspect, render::FrameDescription& frame) {
  gameplay::CameraView camera = level_.camera;
  camera.aspect = aspect;
  camera.tick_alpha = clock_.alpha();
  camera.has_prev = has_prev_view_;
  camera.prev_view_proj = prev_view_proj_;
  extractor_.extract(jobs_, *level_.registry, level_.trees, camera, frame, extraction_stats_);
  frame.ambient = level_.ambient;
  frame.background = level_.background;
  prev_view_proj_ = frame.view.proj * frame.view.view;
  has_prev_view_ = true;
}

}  // namespace halogen::sandbox
