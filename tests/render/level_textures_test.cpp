// The level's tiling materials (tools/level_textures.cpp): the committed PNGs are what the
// generator makes from the committed parameters, every texture tiles without a seam, the
// parameters are honoured, and a bad parameter file fails naming the file and the field.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "halogen/render/error.h"
#include "halogen/render/host_image.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/render/srgb.h"
#include "halogen/testing/golden.h"
#include "level_textures.h"

namespace halogen::render {
namespace {

namespace fs = std::filesystem;

int channel(const HostImage& image, uint32_t x, uint32_t y, int c) {
  return std::to_integer<int>(image.pixels[(std::size_t(y) * image.width + x) * 4 + std::size_t(c)]);
}

tools::LevelTextureParams committed_params() {
  return tools::read_level_texture_params(asset_path("textures/level_textures.json"));
}

TEST(LevelTextures, CommittedTexturesAreTheGeneratorsOutputFromTheCommittedParameters) {
  const tools::LevelTextureParams params = committed_params();
  ASSERT_EQ(params.materials.size(), 4u);
  const std::vector<tools::LevelTexture> first = tools::make_level_textures(params);
  const std::vector<tools::LevelTexture> second = tools::make_level_textures(params);
  ASSERT_EQ(first.size(), 3 * params.materials.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    SCOPED_TRACE(first[i].file);
    EXPECT_TRUE(first[i].image.pixels == second[i].image.pixels) << "the generator is not deterministic";
    const HostImage committed = read_image(asset_path("textures/" + first[i].file));
    ASSERT_EQ(committed.width, params.size);
    ASSERT_EQ(committed.height, params.size);
    EXPECT_TRUE(committed.pixels == first[i].image.pixels)
        << "assets/textures/" << first[i].file << " differs from the generator's output: rerun "
        << "build/tools/halogen_make_level_textures assets/textures/level_textures.json";
  }
}

// A material is periodic with the tile: (u + 1, v), (u, v + 1) give the texel (u, v) gives, at
// 4000 seeded places (to float rounding: 0.2 % may sit on a feature's edge). Shifted by a part of
// a tile instead, most texels differ: the check can fail. The normal and occlusion images come
// from the height with wrapped differences, so they tile when the height does.
TEST(LevelTextures, EveryMaterialRepeatsExactlyWithTheTile) {
  const tools::LevelTextureParams params = committed_params();
  auto differ = [](const tools::LevelTexel& a, const tools::LevelTexel& b) {
    float d = std::abs(a.height - b.height) * 0.05f + std::abs(a.roughness - b.roughness) + std::abs(a.metallic - b.metallic);
    for (int c = 0; c < 3; ++c) d += std::abs(a.albedo[std::size_t(c)] - b.albedo[std::size_t(c)]);
    return d > 1e-3f;
  };
  for (const tools::LevelMaterialParams& m : params.materials) {
    SCOPED_TRACE(m.name);
    int seams = 0, shifted = 0;
    constexpr int kSamples = 4000;
    uint32_t state = 12345;
    auto next = [&] {
      state = state * 1664525u + 1013904223u;
      return float(state >> 8) / 16777216.0f;
    };
    for (int i = 0; i < kSamples; ++i) {
      const float u = next(), v = next();
      const tools::LevelTexel here = tools::sample_level_material(m, u, v, params.size);
      seams += differ(here, tools::sample_level_material(m, u + 1.0f, v, params.size)) ? 1 : 0;
      seams += differ(here, tools::sample_level_material(m, u, v + 1.0f, params.size)) ? 1 : 0;
      shifted += differ(here, tools::sample_level_material(m, u + 0.3737f, v + 0.219f, params.size)) ? 1 : 0;
    }
    EXPECT_LE(seams, 2 * kSamples / 500) << seams << " of " << 2 * kSamples << " texels differ a tile away";
    EXPECT_GT(shifted, kSamples / 2) << "a part-tile shift changes too little for the check to mean anything";
  }
}

// The albedo's mean (linear) is the parameter's colour within the features' darkening, and
// metallic and roughness sit in their ranges.
TEST(LevelTextures, MaterialsHonourTheirColourRoughnessAndMetalness) {
  const tools::LevelTextureParams params = committed_params();
  const std::vector<tools::LevelTexture> textures = tools::make_level_textures(params);
  for (std::size_t m = 0; m < params.materials.size(); ++m) {
    const tools::LevelMaterialParams& p = params.materials[m];
    SCOPED_TRACE(p.name);
    const HostImage& albedo = textures[3 * m].image;
    const HostImage& orm = textures[3 * m + 2].image;
    double mean[3] = {0, 0, 0}, rough = 0, metal = 0;
    const double n = double(albedo.width) * albedo.height;
    for (uint32_t y = 0; y < albedo.height; ++y)
      for (uint32_t x = 0; x < albedo.width; ++x) {
        for (int c = 0; c < 3; ++c) mean[c] += srgb8_to_linear(uint8_t(channel(albedo, x, y, c))) / n;
        rough += channel(orm, x, y, 1) / 255.0 / n;
        metal += channel(orm, x, y, 2) / 255.0 / n;
      }
    for (int c = 0; c < 3; ++c) {
      EXPECT_GT(mean[c], 0.7 * p.colour[std::size_t(c)]) << "channel " << c;
      EXPECT_LT(mean[c], 1.15 * p.colour[std::size_t(c)]) << "channel " << c;
    }
    EXPECT_GE(rough, p.roughness[0] - 0.02);
    EXPECT_LE(rough, p.roughness[1] + 0.02);
    EXPECT_LE(metal, p.metallic + 0.02);
    if (p.metallic > 0.5f) {
      EXPECT_GT(metal, 0.5 * p.metallic);
    }
  }
}

std::string error_of(const std::string& text) {
  const fs::path dir = fs::path(testing::test_output_dir()) / ("level_textures_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "params.json";
  std::ofstream(file) << text;
  try {
    tools::read_level_texture_params(file.string());
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(LevelTextures, BadParameterFilesFailNamingTheFileAndTheField) {
  const std::string ok = R"("concrete": {"pattern": "concrete"})";
  struct Case {
    std::string text, field;
  } cases[] = {
      {"{", "file"},
      {std::string(R"({"size": 300, "materials": {)") + ok + "}}", "size"},
      {std::string(R"({"size": 8, "materials": {)") + ok + "}}", "size"},
      {R"({"materials": {}})", "materials"},
      {R"({"materials": {"Bad Name": {"pattern": "concrete"}}})", "materials.Bad Name"},
      {R"({"materials": {"a": {"pattern": "marble"}}})", "materials.a.pattern"},
      {R"({"materials": {"a": {"pattern": "concrete", "colour": [0.5, 0.5]}}})", "materials.a.colour"},
      {R"({"materials": {"a": {"pattern": "concrete", "colour": [0.5, 2, 0.5]}}})", "materials.a.colour[1]"},
      {R"({"materials": {"a": {"pattern": "blocks", "rows": 7}}})", "materials.a.rows"},
      {R"({"materials": {"a": {"pattern": "plate", "columns": 0}}})", "materials.a.columns"},
      {R"({"materials": {"a": {"pattern": "planks", "relief": 1e400}}})", "file"},
      {R"({"materials": {"a": {"pattern": "planks", "shine": 1}}})", "materials.a.shine"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const std::string e = error_of(c.text);
    EXPECT_NE(e.find("params.json"), std::string::npos) << e;
    EXPECT_NE(e.find(": " + c.field + ": "), std::string::npos) << e;
  }
  EXPECT_EQ(error_of(std::string(R"({"materials": {)") + ok + "}}"), "");
  try {
    tools::read_level_texture_params("/nonexistent/params.json");
    ADD_FAILURE() << "a missing file loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/params.json"), std::string::npos);
  }
}

}  // namespace
}  // namespace halogen::render
