// See replay_runner.h.
#include "halogen/sandbox/replay_runner.h"

#include <filesystem>

#include "halogen/render/smoke_scene.h"

namespace halogen::sandbox {

std::string replay_level_path(const Replay& replay) {
  return std::filesystem::path(replay.level).is_absolute() ? replay.level : render::asset_path(replay.level);
}

Level load_replay_level(const Replay& replay, const std::string& replay_name, float aspect) {
  Level level = load_level(replay_level_path(replay), aspect);
  check_compatible(replay, replay_name, replay.level, level_content_hash(level), simulation_settings(replay.tick_seconds));
  level.seed = replay.seed;
  return level;
}

ReplayRun run_replay(Game& game, const Replay& replay, const std::function<void(uint64_t)>& after_tick) {
  ReplayRun run;
  run.hashes.reserve(replay.inputs.size());
  for (std::size_t t = 0; t < replay.inputs.size(); ++t) {
    game.tick(replay.inputs[t]);
    const StateHash h = game.state_hash();
    run.hashes.push_back(h);
    if (!run.divergence) run.divergence = compare_to_recording(replay, t + 1, h);
    if (after_tick) after_tick(t + 1);
  }
  return run;
}

Replay record_autopilot(const Autopilot& pilot, jobs::JobScheduler& jobs,
                        const std::function<void(uint64_t, const gameplay::PlayerState&)>& on_tick, float aspect) {
  Replay replay;
  replay.level = pilot.level;
  Level level = load_level(render::asset_path(pilot.level), aspect);
  replay.level_hash = level_content_hash(level);
  replay.seed = level.seed;
  replay.settings = simulation_settings(replay.tick_seconds);
  replay.markers = pilot.markers;
  Game game(std::move(level), jobs, replay.tick_seconds);
  const AutopilotStep step = pilot.start();
  for (uint64_t t = 0; t < pilot.ticks; ++t) {
    const gameplay::PlayerInput in = step(t, game.player().state());
    game.tick(in);
    replay.inputs.push_back(in);
    replay.hashes.push_back(game.state_hash());
    if (on_tick) on_tick(t + 1, game.player().state());
  }
  return replay;
}

}  // namespace halogen::sandbox
