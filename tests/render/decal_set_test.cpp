// load_decal_set: the committed assets/decals set loads as the renderer expects, its PNGs are
// exactly what tools/decal_textures.cpp makes, and every bad file fails with an Error naming
// the file and the offending kind, key or image. No Vulkan device needed.
#include <filesystem>
#include <fstream>
#include <initializer_list>

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "decal_textures.h"
#include "halogen/render/decal_set.h"
#include "halogen/render/vk_check.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/testing/golden.h"

namespace halogen::render {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

uint8_t channel(const HostImage& image, uint32_t x, uint32_t y, uint32_t c) {
  return uint8_t(image.pixels[(std::size_t(y) * image.width + x) * 4 + c]);
}

TEST(DecalSet, CommittedSetLoadsTheFourKinds) {
  const DecalSet set = load_decal_set(render::asset_path("decals/decals.json"));
  ASSERT_EQ(set.kinds.size(), 4u);
  EXPECT_EQ(set.size, 256u);
  const char* names[] = {"bullet_hole", "poster", "crack", "stain"};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(set.kinds[i].name, names[i]);
    EXPECT_EQ(set.find(names[i]), i);
    EXPECT_EQ(set.kinds[i].albedo.width, 256u);
    EXPECT_EQ(set.kinds[i].albedo.height, 256u);
    EXPECT_LT(set.kinds[i].fade_start_degrees, set.kinds[i].fade_end_degrees);
  }
  EXPECT_EQ(set.find("scorch"), -1);

  const DecalKind& bullet = set.kinds[0];
  EXPECT_FALSE(bullet.normal.empty());
  EXPECT_FALSE(bullet.writes_specular);
  EXPECT_EQ(channel(bullet.albedo, 0, 0, 3), 0);        // corner: the surface shows through
  EXPECT_EQ(channel(bullet.albedo, 128, 128, 3), 255);  // the hole

  const DecalKind& poster = set.kinds[1];
  EXPECT_TRUE(poster.normal.empty());
  EXPECT_TRUE(poster.writes_specular);
  EXPECT_FLOAT_EQ(poster.spec_power, 4.0f);
  EXPECT_FLOAT_EQ(poster.spec_intensity, 0.02f);
  EXPECT_GT(channel(poster.albedo, 128, 128, 3), 0.9 * 255);
  EXPECT_EQ(channel(poster.albedo, 2, 128, 3), 0);

  EXPECT_FALSE(set.kinds[2].normal.empty());
  EXPECT_FALSE(set.kinds[2].writes_specular);
  EXPECT_TRUE(set.kinds[3].normal.empty());
  EXPECT_TRUE(set.kinds[3].writes_specular);
  EXPECT_FLOAT_EQ(set.kinds[3].spec_power, 64.0f);
  EXPECT_FLOAT_EQ(set.kinds[3].spec_intensity, 0.35f);
}

// The committed PNGs are the generator's output (rerun halogen_make_decal_textures assets/decals
// after changing it), and the generator gives the same pixels every run.
TEST(DecalSet, CommittedTexturesAreTheGeneratorsDeterministicOutput) {
  const std::vector<tools::DecalTexture> first = tools::make_decal_textures();
  const std::vector<tools::DecalTexture> second = tools::make_decal_textures();
  ASSERT_EQ(first.size(), 6u);
  ASSERT_EQ(second.size(), first.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    SCOPED_TRACE(first[i].file);
    EXPECT_EQ(first[i].file, second[i].file);
    EXPECT_TRUE(first[i].image.pixels == second[i].image.pixels);
    const HostImage committed = read_image(render::asset_path("decals/" + first[i].file));
    ASSERT_EQ(committed.width, first[i].image.width);
    ASSERT_EQ(committed.height, first[i].image.height);
    EXPECT_TRUE(committed.pixels == first[i].image.pixels)
        << "assets/decals/" << first[i].file << " differs from tools/decal_textures.cpp's output";
  }
}

TEST(DecalSet, NormalMapsAreFlatAwayFromTheRelief) {
  for (const tools::DecalTexture& t : tools::make_decal_textures()) {
    if (t.file.find("_normal") == std::string::npos) continue;
    SCOPED_TRACE(t.file);
    for (auto [x, y] : {std::pair{0u, 0u}, {255u, 0u}, {0u, 255u}, {255u, 255u}, {4u, 128u}}) {
      EXPECT_EQ(channel(t.image, x, y, 0), 128);
      EXPECT_EQ(channel(t.image, x, y, 1), 128);
      EXPECT_EQ(channel(t.image, x, y, 2), 255);
    }
  }
}

// Bad files next to small images, in a scratch folder.
class DecalSetErrors : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: ctest runs each test in its own process, in parallel.
    dir_ = fs::path(testing::test_output_dir()) / ("decal_set_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    image(32, 32, "a32.png");
    image(32, 32, "b32.png");
    image(16, 16, "c16.png");
    image(32, 16, "wide.png");
    image(24, 24, "odd24.png");
    image(8, 8, "tiny8.png");
    image(4096, 4096, "huge4096.png", 1);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static void image(uint32_t w, uint32_t h, const std::string& name, uint32_t channels = 4) {
    HostImage img;
    img.width = w;
    img.height = h;
    img.channels = channels;
    img.pixels.assign(std::size_t(w) * h * channels, std::byte{200});
    write_image(img, (dir_ / name).string());
  }
  static json kind(const std::string& name, const std::string& albedo = "a32.png") {
    return json{{"name", name}, {"albedo", albedo}};
  }
  static json set_of(std::initializer_list<json> kinds) { return json{{"kinds", json(kinds)}}; }

  // Writes `text` as `file` and expects load_decal_set to throw an Error whose message names the
  // file and contains every one of `needles`.
  static void expect_error(const std::string& file, const std::string& text, std::initializer_list<std::string> needles) {
    SCOPED_TRACE(file);
    const fs::path path = dir_ / file;
    std::ofstream(path) << text;
    expect_error_at(path.string(), file, needles);
  }
  static void expect_error(const std::string& file, const json& doc, std::initializer_list<std::string> needles) {
    expect_error(file, doc.dump(2), needles);
  }
  static void expect_error_at(const std::string& path, const std::string& file, std::initializer_list<std::string> needles) {
    try {
      load_decal_set(path);
      ADD_FAILURE() << file << " loaded";
    } catch (const Error& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(file), std::string::npos) << message;
      for (const std::string& n : needles) EXPECT_NE(message.find(n), std::string::npos) << "'" << n << "' not in: " << message;
    }
  }

  static fs::path dir_;
};
fs::path DecalSetErrors::dir_;

TEST_F(DecalSetErrors, AGoodSmallSetLoads) {
  json doc = set_of({kind("a"), kind("b", "b32.png")});
  doc["kinds"][0]["normal"] = "b32.png";
  doc["kinds"][1]["specular"] = {{"power", 1448.15}, {"intensity", 1}};
  doc["kinds"][1]["fade_angles"] = {0, 90};
  std::ofstream(dir_ / "good.json") << doc.dump();
  const DecalSet set = load_decal_set((dir_ / "good.json").string());
  ASSERT_EQ(set.kinds.size(), 2u);
  EXPECT_EQ(set.size, 32u);
  EXPECT_FALSE(set.kinds[0].normal.empty());
  EXPECT_FALSE(set.kinds[0].writes_specular);
  EXPECT_TRUE(set.kinds[1].writes_specular);
  EXPECT_FLOAT_EQ(set.kinds[1].fade_end_degrees, 90.0f);
}

TEST_F(DecalSetErrors, MissingOrUnreadableFilesAreNamed) {
  expect_error_at((dir_ / "no_such_set.json").string(), "no_such_set.json", {"no such file"});
  fs::create_directories(dir_ / "folder_set.json");
  expect_error_at((dir_ / "folder_set.json").string(), "folder_set.json", {"no such file"});
  expect_error("missing_image.json", set_of({kind("hole", "not_there.png")}), {"hole", "albedo", "not_there.png"});
  expect_error("missing_normal.json", [] {
    json d = set_of({kind("hole")});
    d["kinds"][0]["normal"] = "no_normal.png";
    return d;
  }(), {"hole", "normal", "no_normal.png"});
}

TEST_F(DecalSetErrors, MalformedOrMisshapenDocumentsAreRejected) {
  expect_error("malformed.json", std::string("{ \"kinds\": [ {\"name\": \"a\", "), {"malformed JSON"});
  expect_error("array_top.json", std::string("[1, 2]"), {"expected an object"});
  expect_error("no_kinds.json", std::string("{}"), {"\"kinds\""});
  expect_error("kinds_number.json", std::string("{\"kinds\": 3}"), {"\"kinds\""});
  expect_error("empty_kinds.json", std::string("{\"kinds\": []}"), {"kinds", "empty"});
  expect_error("kind_not_object.json", std::string("{\"kinds\": [7]}"), {"kinds[0]", "expected an object"});
  expect_error("top_typo.json", json{{"kinds", json::array({kind("a")})}, {"kind", 1}}, {"unknown key 'kind'"});
}

TEST_F(DecalSetErrors, UnknownKeysAreRejectedByName) {
  json typo = set_of({kind("poster")});
  typo["kinds"][0]["spec_powr"] = 4;
  expect_error("spec_powr.json", typo, {"poster", "unknown key 'spec_powr'"});
  json inner = set_of({kind("poster")});
  inner["kinds"][0]["specular"] = {{"power", 4}, {"intensty", 0.1}};
  expect_error("intensty.json", inner, {"poster", "specular", "unknown key 'intensty'"});
}

TEST_F(DecalSetErrors, NamesMustBePresentAndUnique) {
  expect_error("duplicate.json", set_of({kind("stain"), kind("crack"), kind("stain")}), {"kinds[2]", "stain", "duplicate"});
  expect_error("no_name.json", set_of({json{{"albedo", "a32.png"}}}), {"kinds[0].name"});
  expect_error("empty_name.json", set_of({kind("")}), {"kinds[0].name"});
  expect_error("no_albedo.json", set_of({json{{"name", "crack"}}}), {"crack", "missing key 'albedo'"});
  json no_power = set_of({kind("wet")});
  no_power["kinds"][0]["specular"] = {{"intensity", 0.5}};
  expect_error("no_power.json", no_power, {"wet", "specular", "missing key 'power'"});
}

TEST_F(DecalSetErrors, ImagesMustBeSquarePowersOfTwoOfOneSize) {
  json mixed = set_of({kind("hole")});
  mixed["kinds"][0]["normal"] = "c16.png";
  expect_error("mixed_sizes.json", mixed, {"hole", "normal", "c16.png", "differs"});
  expect_error("mixed_kinds.json", set_of({kind("a"), kind("b", "c16.png")}), {"'b'", "c16.png", "differs"});
  expect_error("wide.json", set_of({kind("a", "wide.png")}), {"'a'", "wide.png", "not square"});
  expect_error("odd.json", set_of({kind("a", "odd24.png")}), {"'a'", "odd24.png", "power of two"});
  expect_error("tiny.json", set_of({kind("a", "tiny8.png")}), {"'a'", "tiny8.png", "16, 2048"});
  expect_error("huge.json", set_of({kind("a", "huge4096.png")}), {"'a'", "huge4096.png", "16, 2048"});
}

TEST_F(DecalSetErrors, ValuesOutOfRangeOrNotFiniteAreRejected) {
  struct Case {
    const char* file;
    const char* key;
    json value;
    const char* needle;
  };
  const Case cases[] = {
      {"strength_high.json", "normal_strength", 4.5, "normal_strength"},
      {"strength_low.json", "normal_strength", -0.1, "normal_strength"},
      {"strength_text.json", "normal_strength", "one", "normal_strength"},
      {"power_low.json", "specular", {{"power", 0.5}, {"intensity", 0.1}}, "specular.power"},
      {"power_high.json", "specular", {{"power", 1500}, {"intensity", 0.1}}, "specular.power"},
      {"intensity_high.json", "specular", {{"power", 8}, {"intensity", 1.5}}, "specular.intensity"},
      {"intensity_low.json", "specular", {{"power", 8}, {"intensity", -0.5}}, "specular.intensity"},
      {"specular_number.json", "specular", 8, "specular"},
      {"fade_reversed.json", "fade_angles", {80, 60}, "fade_angles"},
      {"fade_equal.json", "fade_angles", {60, 60}, "fade_angles"},
      {"fade_negative.json", "fade_angles", {-5, 60}, "fade_angles[0]"},
      {"fade_beyond.json", "fade_angles", {10, 95}, "fade_angles[1]"},
      {"fade_three.json", "fade_angles", {10, 20, 30}, "fade_angles"},
  };
  for (const Case& c : cases) {
    json doc = set_of({kind("k")});
    doc["kinds"][0][c.key] = c.value;
    expect_error(c.file, doc, {"'k'", c.needle});
  }
  // JSON has no NaN or infinity literals, and nlohmann_json refuses overflowing numbers while
  // parsing, so infinity can only come as a malformed document.
  const std::string inf = R"({"kinds": [{"name": "k", "albedo": "a32.png", "normal_strength": 1e999}]})";
  expect_error("infinite.json", inf, {"malformed JSON", "1e999"});
  const std::string nan = R"({"kinds": [{"name": "k", "albedo": "a32.png", "normal_strength": NaN}]})";
  expect_error("nan.json", nan, {"malformed JSON"});
}

TEST_F(DecalSetErrors, AtMost64Kinds) {
  json kinds = json::array();
  for (int i = 0; i < 64; ++i) kinds.push_back(kind(std::to_string(i) + "k"));  // "k" + ...: GCC 12 -Wrestrict false positive
  std::ofstream(dir_ / "kinds64.json") << json{{"kinds", kinds}}.dump();
  EXPECT_EQ(load_decal_set((dir_ / "kinds64.json").string()).kinds.size(), 64u);
  kinds.push_back(kind("k64"));
  expect_error("kinds65.json", json{{"kinds", kinds}}, {"65 kinds", "at most 64"});
}

}  // namespace
}  // namespace halogen::render
