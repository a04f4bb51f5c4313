// Replays (sandbox/replay.h, replay_runner.h): the file format round-trips and refuses every
// kind of bad file naming the problem (a fuzzer included); replaying the recorded runs in
// tests/replays reproduces every tick's state hash with 1 and 3 workers; a deliberate change
// (an input, the seed, a setting, the level) is caught at the right tick or refused up front.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "halogen/gameplay/components.h"
#include "halogen/render/vk_check.h"
#include "halogen/sandbox/autopilot.h"
#include "halogen/sandbox/game.h"
#include "halogen/sandbox/replay.h"
#include "halogen/testing/second_process.h"
#include "halogen/sandbox/replay_runner.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/testing/golden.h"

namespace halogen::sandbox {
namespace {

std::string test_replay(const std::string& name) { return std::string(HALOGEN_TEST_REPLAY_DIR) + "/" + name + ".hreplay"; }

std::string parse_error(const std::string& bytes) {
  try {
    parse_replay(bytes, "x.hreplay");
  } catch (const render::Error& e) {
    return e.what();
  }
  return "";
}

// A file body with its checksum appended, so an edit reaches the field checks behind it.
std::string restamp(const std::string& body) {
  const uint64_t sum = replay_checksum(body);
  return body + std::string(reinterpret_cast<const char*>(&sum), sizeof sum);
}
std::string body_of(const std::string& bytes) { return bytes.substr(0, bytes.size() - 8); }

Replay small_replay() {
  Replay r;
  r.level = "levels/industrial.json";
  r.level_hash = 0x1234;
  r.seed = 42;
  r.settings = simulation_settings(r.tick_seconds);
  for (uint64_t t = 0; t < 300; ++t) r.inputs.push_back(demo_autopilot(t * 3));
  r.markers = {{10, kCheckState, "early"}, {200, uint8_t(kCheckFrame | kCheckState), "shot"}};
  for (uint64_t t = 0; t < 300; ++t) {
    StateHash h;
    h.total = t * 0x9e3779b97f4a7c15ull;
    for (std::size_t p = 0; p < kStatePartCount; ++p) h.parts[p] = uint32_t(t * 31 + p);
    r.hashes.push_back(h);
  }
  return r;
}

TEST(ReplayFile, RoundTripsEveryField) {
  const Replay r = small_replay();
  const std::string bytes = serialize_replay(r);
  const Replay back = parse_replay(bytes, "x.hreplay");
  EXPECT_EQ(back.level, r.level);
  EXPECT_EQ(back.level_hash, r.level_hash);
  EXPECT_EQ(back.seed, r.seed);
  EXPECT_EQ(back.tick_seconds, r.tick_seconds);
  EXPECT_EQ(back.settings, r.settings);
  ASSERT_EQ(back.inputs.size(), r.inputs.size());
  for (std::size_t t = 0; t < r.inputs.size(); ++t)
    EXPECT_EQ(std::memcmp(&back.inputs[t], &r.inputs[t], sizeof(gameplay::PlayerInput)), 0) << "tick " << t;
  EXPECT_EQ(back.markers, r.markers);
  EXPECT_EQ(back.hashes, r.hashes);
  // Delta coding: the demo's inputs change rarely, so 300 ticks of them take far less than raw.
  const std::size_t fixed = serialize_replay(Replay{}).size();
  EXPECT_LT(bytes.size() - fixed - r.hashes.size() * (8 + 4 * kStatePartCount), r.inputs.size() * sizeof(gameplay::PlayerInput) / 4);
}

TEST(ReplayFile, BadFilesAreRefusedNamingTheFileAndTheProblem) {
  const std::string bytes = serialize_replay(small_replay());
  auto expect = [](const std::string& what, const std::string& needle) {
    const std::string e = parse_error(what);
    EXPECT_NE(e.find("replay 'x.hreplay'"), std::string::npos) << e;
    EXPECT_NE(e.find(needle), std::string::npos) << "'" << needle << "' not in: " << e;
  };
  expect("NOTAREPLAYFILE", "bad magic");
  expect(bytes.substr(0, 10), "truncated in the version");
  std::string version = bytes;
  version[8] = 1;
  expect(version, "format version 1, this build reads version 2 (version 1 had no state hashes");
  expect(bytes.substr(0, bytes.size() - 30), "checksum mismatch");
  std::string flipped = bytes;
  flipped[40] ^= 0x10;
  expect(flipped, "checksum mismatch");
  expect(restamp(body_of(bytes).substr(0, bytes.size() - 8 - 200)), "truncated in the state hashes");
  expect(restamp(body_of(bytes) + "xx"), "2 unexpected bytes after the state hashes");

  // Field checks behind a valid checksum: a NaN input, a marker past the end, a bad name.
  Replay nan = small_replay();
  nan.inputs[77].look_delta.x = std::numeric_limits<float>::quiet_NaN();
  expect(serialize_replay(nan), "tick 78 has a non-finite input");
  Replay late = small_replay();
  late.markers.push_back({301, kCheckState, "late"});
  expect(serialize_replay(late), "marker 2 ('late') is at tick 301, outside 1..300");
  Replay badname = small_replay();
  badname.markers[0].name = "Bad Name";
  expect(serialize_replay(badname), "a name is [a-z0-9_]+");
  Replay order = small_replay();
  std::swap(order.markers[0], order.markers[1]);
  expect(serialize_replay(order), "out of tick order");
  Replay few = small_replay();
  few.hashes.resize(10);
  expect(serialize_replay(few), "10 state hashes for 300 ticks");
  Replay tick = small_replay();
  tick.tick_seconds = 0.0;
  expect(serialize_replay(tick), "tick length 0 s is outside");

  try {
    load_replay("/nonexistent/x.hreplay");
    ADD_FAILURE() << "a missing file loaded";
  } catch (const render::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'/nonexistent/x.hreplay' does not exist"), std::string::npos) << e.what();
  }
}


// Random mutations of a valid file (bit flips, byte overwrites, truncations, insertions,
// duplicated chunks), half with a re-stamped checksum so they reach the field parser: every
// one either loads or is refused with a render::Error naming the file; nothing else escapes
// (and under ASan nothing reads out of bounds).
TEST(ReplayFile, FuzzedFilesLoadOrAreRefusedCleanly) {
  const std::string good = serialize_replay(small_replay());
  std::mt19937_64 rng(20261215);
  int refused = 0, loaded = 0;
  for (int i = 0; i < 4000; ++i) {
    std::string b = good;
    const int edits = 1 + int(rng() % 4);
    for (int e = 0; e < edits && !b.empty(); ++e) {
      const std::size_t at = rng() % b.size();
      switch (rng() % 5) {
        case 0: b[at] = char(b[at] ^ (1 << (rng() % 8))); break;
        case 1: b[at] = char(rng()); break;
        case 2: b.resize(at); break;
        case 3: b.insert(at, std::string(1 + rng() % 16, char(rng()))); break;
        case 4: b.insert(at, b.substr(rng() % b.size(), 1 + rng() % 64)); break;
      }
    }
    if (i % 2 && b.size() >= 20) b = restamp(body_of(b));
    try {
      parse_replay(b, "fuzz.hreplay");
      ++loaded;
    } catch (const render::Error& e) {
      ++refused;
      ASSERT_EQ(std::string(e.what()).rfind("replay 'fuzz.hreplay'", 0), 0u) << e.what();
    }
  }
  EXPECT_GT(refused, 3000);  // a mutation that still parses is a valid file (a changed input)
  std::printf("fuzz: %d refused, %d still valid\n", refused, loaded);
}

// check_compatible: another level file, an edited level, a changed setting are each refused
// with the difference named.
TEST(ReplayFile, ReplaysForAnotherLevelOrOtherSettingsAreRefused) {
  const Replay r = load_replay(test_replay("corridor_walk"));
  const auto settings = simulation_settings(r.tick_seconds);
  auto error = [&](const std::string& level, uint64_t hash, const std::vector<SimulationSetting>& s) {
    try {
      check_compatible(r, "c.hreplay", level, hash, s);
    } catch (const render::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error(r.level, r.level_hash, settings), "");
  EXPECT_NE(error("levels/other.json", r.level_hash, settings).find("recorded in level 'levels/industrial.json', not 'levels/other.json'"),
            std::string::npos);
  EXPECT_NE(error(r.level, r.level_hash ^ 1, settings).find("another version of level"), std::string::npos);
  auto faster = settings;
  for (SimulationSetting& s : faster)
    if (s.name == "player.walk_speed") s.value = 6.0;
  EXPECT_NE(error(r.level, r.level_hash, faster).find("player.walk_speed = 5, this build has 6"), std::string::npos);
  auto more = settings;
  more.push_back({"player.new_knob", 1.0});
  EXPECT_NE(error(r.level, r.level_hash, more).find("without the setting player.new_knob"), std::string::npos);
  // The level as it is now is the one every test replay was recorded in.
  EXPECT_EQ(level_content_hash(load_level(render::asset_path(r.level), 1.0f)), r.level_hash)
      << "assets/levels/industrial.json or its scripts changed: refresh the replays (docs/REPLAYS.md)";
}

ReplayRun replay_with(const Replay& replay, uint32_t workers, const std::string& name = "r") {
  jobs::SchedulerConfig config;
  config.threads = workers;
  jobs::JobScheduler jobs(config);
  Game game(load_replay_level(replay, name, 16.0f / 9.0f), jobs, replay.tick_seconds);
  ReplayRun run;
  EXPECT_TRUE(jobs.run_main([&] { run = run_replay(game, replay); }).ok());
  return run;
}

// The determinism matrix, simulation half: each test replay gives its recorded hash at every
// tick with 1 worker and with 3 (the frame half, LP_NUM_THREADS, is tests/replays' ctest).
class RecordedReplay : public ::testing::TestWithParam<const char*> {};
TEST_P(RecordedReplay, ReproducesEveryTickHashWithOneAndThreeWorkers) {
  const Replay replay = load_replay(test_replay(GetParam()));
  ASSERT_EQ(replay.hashes.size(), replay.inputs.size());
  for (uint32_t workers : {1u, 3u}) {
    const ReplayRun run = replay_with(replay, workers);
    EXPECT_FALSE(run.divergence) << workers << " workers: " << run.divergence->describe();
    EXPECT_EQ(run.hashes, replay.hashes);
  }
}
INSTANTIATE_TEST_SUITE_P(TestReplays, RecordedReplay, ::testing::Values("corridor_walk", "courtyard_fight", "stress"));

// Deliberate changes are found where they happen: an input edited at tick 300 diverges at
// tick 300 exactly, in the player (and what follows it), never earlier.
TEST(ReplayDivergence, AnEditedInputDivergesAtItsTickInThePlayer) {
  Replay replay = load_replay(test_replay("corridor_walk"));
  replay.inputs[299].jump = true;  // tick 300
  const ReplayRun run = replay_with(replay, 2);
  ASSERT_TRUE(run.divergence);
  EXPECT_EQ(run.divergence->tick, 300u);
  ASSERT_FALSE(run.divergence->parts.empty());
  EXPECT_EQ(run.divergence->parts[0], "player") << run.divergence->describe();
  EXPECT_EQ(std::count(run.divergence->parts.begin(), run.divergence->parts.end(), "LightComponent"), 0)
      << "a jump moved no light: " << run.divergence->describe();
  for (uint64_t t = 0; t < 299; ++t) ASSERT_EQ(run.hashes[t], replay.hashes[t]) << "tick " << t + 1;
}

// Another seed: the flickering tubes draw from the seeded source from the first tick, so the
// run diverges at tick 1 in the lights alone; the player walks the same path.
TEST(ReplayDivergence, AnotherSeedDivergesAtTheFirstTickInTheLightsOnly) {
  Replay replay = load_replay(test_replay("corridor_walk"));
  replay.seed += 1;
  const ReplayRun run = replay_with(replay, 2);
  ASSERT_TRUE(run.divergence);
  EXPECT_EQ(run.divergence->tick, 1u);
  EXPECT_EQ(run.divergence->parts, std::vector<std::string>{"LightComponent"}) << run.divergence->describe();
  EXPECT_EQ(run.hashes.back().parts[std::size_t(StatePart::player)], replay.hashes.back().parts[std::size_t(StatePart::player)]);
}

// Recording an autopilot with 1 worker, with 2, and with 2 in a second process gives the same
// bytes (the recorder is deterministic too).
TEST(ReplayRecording, RecordingTheSameAutopilotWithOneOrTwoWorkersOrInASecondProcessGivesTheSameFile) {
  const Autopilot* pilot = find_autopilot("stress");
  ASSERT_NE(pilot, nullptr);
  Autopilot shorter = *pilot;
  shorter.ticks = 240;
  shorter.markers.clear();
  std::string a, b;
  for (std::string* out : {&a, &b}) {
    jobs::SchedulerConfig config;
    config.threads = out == &a ? 1 : 2;
    jobs::JobScheduler jobs(config);
    ASSERT_TRUE(jobs.run_main([&] { *out = serialize_replay(record_autopilot(shorter, jobs)); }).ok());
  }
  EXPECT_EQ(a, b) << "1 against 2 workers";
  EXPECT_EQ(halogen::testing::result_of_a_second_process(b), b) << "a second process";
  const Replay r = parse_replay(a, "stress");
  EXPECT_EQ(r.inputs.size(), 240u);
  EXPECT_EQ(r.hashes.size(), 240u);
}

}  // namespace
}  // namespace halogen::sandbox
