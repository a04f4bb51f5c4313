// The sandbox's level loader and the bake (docs/BAKING.md "In the sandbox"): the level's probes
// become ProbeComponents filled from <level>.probes.json when its content hash matches, the
// lightmaps a render::LightmapSet; a missing, stale or corrupt file is a warning naming it and
// the level runs with unbaked probes. The default level's committed probe file is loaded.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "halogen/bake/level_bake.h"
#include "halogen/bake/lightmap.h"
#include "halogen/bake/probe_file.h"
#include "halogen/bake/trace_scene.h"
#include "halogen/ecs/view.h"
#include "halogen/gameplay/components.h"
#include "halogen/render/error.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/sandbox/game.h"
#include "halogen/sandbox/level.h"

namespace halogen::sandbox {
namespace {

namespace fs = std::filesystem;

const char* kLevel = R"({
  "boxes": [ {"half_extents": [3, 0.1, 3], "position": [0, -0.1, 0]},
             {"half_extents": [0.5, 1, 0.5], "position": [1, 1, 0], "color": [0.8, 0.3, 0.2]} ],
  "lights": [ {"type": "point", "position": [0, 2, 1], "radius": 5, "intensity": 2 } ],
  "sky": {},
  "probes": [[0, 1, 0], [-1.5, 0.5, 1]],
  "probe_radius": 2.5
})";

std::vector<gameplay::ProbeComponent> probes_of(const Level& level) {
  std::vector<gameplay::ProbeComponent> out;
  level.registry->view<const gameplay::ProbeComponent>().each([&](const gameplay::ProbeComponent& p) { out.push_back(p); });
  return out;
}

struct SmallLevel {
  fs::path dir;
  fs::path file;
  explicit SmallLevel(const std::string& name, const std::string& text = kLevel) {
    dir = fs::temp_directory_path() / ("halogen_baked_light." + std::to_string(::getpid())) / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    file = dir / "small.json";
    std::ofstream(file) << text;
  }
  ~SmallLevel() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::string stem() const { return (dir / "small").string(); }
  // What halogen_bake writes for the level, through the bake library (few samples: quick).
  bake::Lightmap bake() const {
    bake::ProbeBakeSettings settings;
    settings.samples = 64;
    settings.bounces = 1;
    const bake::LevelBake lb = bake::prepare_level_bake(file.string(), settings);
    const bake::TraceScene traced(lb.scene.asset, bake::TraceScene::instance_parts(lb.scene.asset));
    jobs::JobScheduler jobs;
    const bake::ProbeBake probes = bake::bake_probes(jobs, traced, lb.lights, lb.positions, settings);
    bake::write_probe_file(lb.probe_file, {lb.content_hash, settings, probes.seconds, lb.positions, probes.probes});
    bake::LightmapSettings lm;
    lm.samples = 4;
    lm.texels_per_metre = 2.0f;
    lm.parts = lb.lightmap_parts;
    bake::Lightmap map = bake::bake_lightmap(jobs, traced, lb.lights, lm);
    bake::write_lightmap_files(lb.lightmap_stem, map, bake::lightmap_content_hash(lb.scene.asset, lb.lights, lm), lm);
    return map;
  }
};

TEST(BakedLight, TheDefaultLevelsProbesAreLoadedFromItsCommittedFile) {
  const Level level = load_level(render::asset_path("levels/industrial.json"), 16.0f / 9.0f);
  const auto file = bake::read_probe_file(render::asset_path("levels/industrial.probes.json"));
  ASSERT_TRUE(file.has_value());
  EXPECT_EQ(level.probe_bake.state, "baked") << level.probe_bake.message;
  const std::vector<gameplay::ProbeComponent> probes = probes_of(level);
  ASSERT_EQ(probes.size(), file->probes.size());
  const ProbeCounts counts = count_probes(*level.registry);
  EXPECT_EQ(counts.probes, probes.size());
  EXPECT_EQ(counts.baked, probes.size());
  // Created last, in the file's order: the first probe is the file's first.
  std::vector<std::pair<ecs::Entity, gameplay::ProbeComponent>> sorted;
  level.registry->view<const gameplay::ProbeComponent>().each(
      [&](ecs::Entity e, const gameplay::ProbeComponent& p) { sorted.emplace_back(e, p); });
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    EXPECT_EQ(glm::vec3(sorted[i].second.position), file->positions[i]);
    EXPECT_EQ(sorted[i].second.sh, file->probes[i].c);
  }
}

TEST(BakedLight, ABakedLevelGetsItsProbesAndLightmapsAndAMissingBakeIsAWarningWithUnbakedProbes) {
  const SmallLevel small("baked");
  {
    const Level missing = load_level(small.file.string(), 1.0f);
    EXPECT_EQ(missing.probe_bake.state, "missing");
    EXPECT_NE(missing.probe_bake.message.find(small.stem() + ".probes.json is missing"), std::string::npos) << missing.probe_bake.message;
    EXPECT_NE(missing.probe_bake.message.find("halogen_bake " + small.file.string()), std::string::npos) << missing.probe_bake.message;
    EXPECT_EQ(missing.lightmap_bake.state, "missing");
    EXPECT_TRUE(missing.lightmaps.empty());
    const auto probes = probes_of(missing);
    ASSERT_EQ(probes.size(), 2u);
    for (const auto& p : probes) {
      EXPECT_FALSE(p.baked);
      EXPECT_EQ(p.sh[0], glm::vec3(0.0f));
      EXPECT_EQ(p.radius, 2.5f);
    }
  }
  const bake::Lightmap map = small.bake();
  const Level level = load_level(small.file.string(), 1.0f);
  EXPECT_EQ(level.probe_bake.state, "baked") << level.probe_bake.message;
  EXPECT_TRUE(level.probe_bake.message.empty());
  const auto file = bake::read_probe_file(small.stem() + ".probes.json");
  const auto probes = probes_of(level);
  ASSERT_EQ(probes.size(), 2u);
  EXPECT_TRUE(probes[0].baked);
  EXPECT_EQ(probes[0].position, glm::dvec3(0.0, 1.0, 0.0));
  EXPECT_EQ(probes[1].sh, file->probes[1].c);
  EXPECT_GT(probes[0].sh[0].r, 0.0f) << "a lit room: the probe's mean is above zero";

  ASSERT_EQ(level.lightmap_bake.state, "baked") << level.lightmap_bake.message;
  const render::LightmapSet& set = level.lightmaps;
  ASSERT_EQ(set.pages.size(), map.pages.size());
  ASSERT_EQ(set.parts.size(), 2u) << "both boxes' one primitive each";
  // Every texel as baked (through the EXR's half floats), and a box's UVs per vertex.
  for (uint32_t y = 0; y < set.page_size; y += 3)
    for (uint32_t x = 0; x < set.page_size; x += 3) {
      const glm::vec4 want = map.texel(0, x, y);
      const glm::vec4 got = set.sample(0, {(float(x) + 0.5f) / float(set.page_size), (float(y) + 0.5f) / float(set.page_size)});
      for (int c = 0; c < 4; ++c) ASSERT_NEAR(got[c], want[c], 1e-3f * std::max(1.0f, std::abs(want[c]))) << x << ", " << y;
    }
  for (const render::LightmapPart& part : set.parts) {
    ASSERT_EQ(part.triangle_page.size(), 12u);
    ASSERT_EQ(part.vertex_uv.size(), 24u) << "a box's faces have their own vertices: one UV each";
    for (uint32_t page : part.triangle_page) EXPECT_EQ(page, 0u);
  }
  // The level runs: a tick with its probes.
  jobs::JobScheduler jobs;
  Game game(load_level(small.file.string(), 1.0f), jobs);
  ASSERT_TRUE(jobs.run_main([&] { game.tick(); }).ok());
  EXPECT_EQ(count_probes(*game.level().registry).baked, 2u);
}

TEST(BakedLight, AStaleOrCorruptBakeIsAWarningNamingTheFileAndTheLevelStillLoads) {
  const SmallLevel small("stale");
  small.bake();
  std::string moved = kLevel;
  moved.replace(moved.find("\"intensity\": 2"), 14, "\"intensity\": 3");
  std::ofstream(small.file) << moved;
  const Level stale = load_level(small.file.string(), 1.0f);
  EXPECT_EQ(stale.probe_bake.state, "stale");
  EXPECT_NE(stale.probe_bake.message.find(small.stem() + ".probes.json is stale (baked for content"), std::string::npos)
      << stale.probe_bake.message;
  EXPECT_EQ(stale.lightmap_bake.state, "stale");
  EXPECT_NE(stale.lightmap_bake.message.find("small.lightmap.json is stale"), std::string::npos) << stale.lightmap_bake.message;
  EXPECT_TRUE(stale.lightmaps.empty());
  for (const auto& p : probes_of(stale)) EXPECT_FALSE(p.baked);

  std::ofstream(small.stem() + ".probes.json") << "{\"format\": \"halogen-probes\", \"version\": 2, \"probes\": [";  // cut off
  std::ofstream(small.stem() + ".lightmap.json") << "{\"format\": \"halogen-lightmap\"}";
  const Level corrupt = load_level(small.file.string(), 1.0f);
  EXPECT_EQ(corrupt.probe_bake.state, "corrupt");
  EXPECT_NE(corrupt.probe_bake.message.find("probe file " + small.stem() + ".probes.json"), std::string::npos)
      << corrupt.probe_bake.message;
  EXPECT_EQ(corrupt.lightmap_bake.state, "corrupt");
  EXPECT_NE(corrupt.lightmap_bake.message.find("small.lightmap.json is corrupt"), std::string::npos) << corrupt.lightmap_bake.message;
  EXPECT_EQ(probes_of(corrupt).size(), 2u);

  // A page of the wrong size is corrupt too, not a crash.
  std::ofstream(small.file) << kLevel;
  small.bake();
  render::HostImage tiny;
  tiny.width = tiny.height = 4;
  tiny.type = render::PixelType::f32;
  tiny.pixels.resize(4 * 4 * 16);
  render::write_image(tiny, small.stem() + ".lightmap_0.exr");
  const Level small_page = load_level(small.file.string(), 1.0f);
  EXPECT_EQ(small_page.probe_bake.state, "baked");
  EXPECT_EQ(small_page.lightmap_bake.state, "corrupt");
  EXPECT_NE(small_page.lightmap_bake.message.find("is 4 x 4"), std::string::npos) << small_page.lightmap_bake.message;
}

TEST(BakedLight, ABadProbeEntryOrRadiusInTheLevelIsAnErrorNamingIt) {
  std::string bad = kLevel;
  bad.replace(bad.find("[-1.5, 0.5, 1]"), 14, "[1, \"up\"]");
  const SmallLevel entry("entry", bad);
  try {
    load_level(entry.file.string(), 1.0f);
    ADD_FAILURE() << "loaded";
  } catch (const render::Error& e) {
    EXPECT_NE(std::string(e.what()).find("probes[1]: expected [x, y, z]"), std::string::npos) << e.what();
  }
  std::string radius = kLevel;
  radius.replace(radius.find("2.5"), 3, "-1 ");
  const SmallLevel r("radius", radius);
  try {
    load_level(r.file.string(), 1.0f);
    ADD_FAILURE() << "loaded";
  } catch (const render::Error& e) {
    EXPECT_NE(std::string(e.what()).find("probe_radius: expected metres in (0, 1000]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace halogen::sandbox
