// Scene description files: the example loads whole; broken files name the file and the field.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "halogen/render/scene_description.h"
#include "halogen/render/vk_check.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/testing/golden.h"

namespace halogen::render {
namespace {

std::string write_scene(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::path(testing::test_output_dir()) / "scenes";
  std::filesystem::create_directories(dir);
  const auto file = dir / name;
  std::ofstream(file) << text;
  return file.string();
}

std::string error_of(const std::string& path) {
  try {
    load_scene_file(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(SceneDescription, ExampleSceneLoadsModelsBoxesLightsAndCamera) {
  const LoadedScene s = load_scene_file(render::asset_path("scenes/helmet_room.json"));
  EXPECT_TRUE(s.asset.warnings.empty());
  EXPECT_EQ(s.asset.meshes.size(), 6u + 3u);  // FlightHelmet's six meshes and three boxes
  EXPECT_EQ(s.lights.size(), 3u);
  EXPECT_EQ(s.lights[2].type, LocalLightType::spot);
  EXPECT_NEAR(s.lights[2].outer_angle, 28.0f * 3.14159265f / 180.0f, 1e-5f);
  EXPECT_EQ(s.suns.size(), 1u);
  EXPECT_NEAR(glm::length(s.suns[0].direction), 1.0f, 1e-5f);
  for (const MeshAsset& m : s.asset.meshes)
    for (const PrimitiveAsset& p : m.primitives) {
      ASSERT_LT(p.material, s.asset.materials.size());
      ASSERT_LE(p.first_index + p.index_count, s.asset.indices.size());
    }
}

TEST(SceneDescription, SunCascadesAndTheSkyLoadFromTheCourtyardScene) {
  const LoadedScene s = load_scene_file(render::asset_path("scenes/sun_courtyard.json"));
  ASSERT_EQ(s.suns.size(), 1u);
  EXPECT_TRUE(s.suns[0].cast_shadows);
  EXPECT_EQ(s.suns[0].cascades.count, 4u);
  EXPECT_EQ(s.suns[0].cascades.shadow_distance, 60.0f);
  EXPECT_TRUE(s.suns[0].cascades.stabilize);
  EXPECT_TRUE(s.sky.enabled);
  EXPECT_NEAR(s.sky.sun_disc, 1.2f * 3.14159265f / 180.0f, 1e-6f);
  EXPECT_EQ(s.sky.zenith, glm::vec3(0.16f, 0.3f, 0.62f));
  const std::string artist = write_scene("splits.json", R"({"suns": [{"cast_shadows": true,
      "cascades": {"count": 3, "splits": [5, 15, 40], "stabilize": false}}]})");
  const LoadedScene a = load_scene_file(artist);
  EXPECT_EQ(a.suns[0].cascades.splits[1], 15.0f);
  EXPECT_FALSE(a.suns[0].cascades.stabilize);
  EXPECT_FALSE(a.sky.enabled);
}

TEST(SceneDescription, RepeatedNamedEntriesKeepTheirExtras) {
  const std::string file = write_scene("repeat.json", R"({
    "boxes": [{"name": "crate", "position": [1, 0, 0], "repeat": {"count": [3, 1, 2], "step": [2, 0, 5]},
               "extras": {"script": "crate.lua"}}],
    "lights": [{"type": "point", "name": "tube", "position": [0, 3, 0], "radius": 2,
                "repeat": {"count": [1, 1, 4], "step": [0, 0, -3]}}]})");
  const LoadedScene s = load_scene_file(file);
  ASSERT_EQ(s.asset.instances.size(), 6u);
  ASSERT_EQ(s.lights.size(), 4u);
  ASSERT_EQ(s.objects.size(), 10u);
  EXPECT_EQ(s.objects[0].name, "crate_0");
  EXPECT_EQ(s.objects[5].name, "crate_5");
  EXPECT_EQ(s.objects[5].extras, R"({"script":"crate.lua"})");
  EXPECT_EQ(s.objects[5].first, 5u);
  // Cell (x 1, z 1) of the grid: offset (2, 0, 5) from the first copy.
  EXPECT_EQ(glm::vec3(s.asset.instances[4].world[3]), glm::vec3(3.0f, 0.0f, 5.0f));
  EXPECT_EQ(s.objects[9].kind, SceneObject::Kind::light);
  EXPECT_EQ(s.objects[9].name, "tube_3");
  EXPECT_EQ(s.lights[3].position, glm::vec3(0.0f, 3.0f, -9.0f));
  const LoadedScene stairs = load_scene_file(write_scene("stairs.json", R"({"boxes": [{"repeat": {"count": 5, "step": [0, 0.2, -0.3]}}]})"));
  ASSERT_EQ(stairs.asset.instances.size(), 5u);
  EXPECT_NEAR(stairs.asset.instances[4].world[3].y, 0.8f, 1e-6f);
  EXPECT_NEAR(stairs.asset.instances[4].world[3].z, -1.2f, 1e-6f);
  EXPECT_NE(error_of(write_scene("r1.json", R"({"boxes": [{"repeat": {"count": [0, 1, 1]}}]})")).find("boxes[0].repeat.count"),
            std::string::npos);
  EXPECT_NE(error_of(write_scene("r2.json", R"({"boxes": [{"repeat": {"count": [1000, 1000, 1]}}]})")).find("more than 100000"),
            std::string::npos);
  EXPECT_NE(error_of(write_scene("r3.json", R"({"lights": [{"type": "point", "extras": 3}]})")).find("lights[0].extras"),
            std::string::npos);
}

TEST(SceneDescription, BrokenCascadeAndSkySettingsNameTheField) {
  EXPECT_NE(error_of(write_scene("c1.json", R"({"suns": [{"cascades": {"count": 7}}]})")).find("suns[0].cascades.count"),
            std::string::npos);
  EXPECT_NE(error_of(write_scene("c2.json", R"({"suns": [{"cascades": {"count": 2, "splits": [10, 5]}}]})"))
                .find("distances must increase"),
            std::string::npos);
  EXPECT_NE(error_of(write_scene("c3.json", R"({"suns": [{"cascades": {"count": 2, "splits": [10]}}]})"))
                .find("suns[0].cascades.splits"),
            std::string::npos);
  EXPECT_NE(error_of(write_scene("c4.json", R"({"suns": [{"cast_shadows": "yes"}]})")).find("suns[0].cast_shadows"),
            std::string::npos);
  EXPECT_NE(error_of(write_scene("s1.json", R"({"sky": [1, 2]})")).find("sky: expected an object"), std::string::npos);
  EXPECT_NE(error_of(write_scene("s2.json", R"({"sky": {"zenith": [0, "x", 0]}})")).find("sky.zenith[1]"),
            std::string::npos);
}

TEST(SceneDescription, BrokenFilesNameTheFileAndTheField) {
  EXPECT_NE(error_of("/nonexistent/scene.json").find("/nonexistent/scene.json"), std::string::npos);
  const std::string bad_json = write_scene("bad.json", "{ \"lights\": [ ");
  EXPECT_NE(error_of(bad_json).find("not valid JSON"), std::string::npos) << error_of(bad_json);
  // A number beyond a double (the scene fuzzer's find: nlohmann's out_of_range, not a parse error).
  const std::string huge = write_scene("huge.json", R"({"camera": {"position": [5, 5555e5555555, 1]}})");
  EXPECT_NE(error_of(huge).find("not valid JSON"), std::string::npos) << error_of(huge);
  const std::string bad_radius =
      write_scene("radius.json", R"({"lights": [{"type": "point"}, {"type": "point", "radius": -1}]})");
  EXPECT_NE(error_of(bad_radius).find("lights[1].radius"), std::string::npos) << error_of(bad_radius);
  const std::string bad_type = write_scene("type.json", R"({"lights": [{"type": "area"}]})");
  EXPECT_NE(error_of(bad_type).find("lights[0].type"), std::string::npos) << error_of(bad_type);
  const std::string not_array = write_scene("array.json", R"({"models": {"gltf": "x.gltf"}})");
  EXPECT_NE(error_of(not_array).find("models: expected an array"), std::string::npos) << error_of(not_array);
  const std::string missing_model = write_scene("model.json", R"({"models": [{"gltf": "missing.gltf"}]})");
  EXPECT_NE(error_of(missing_model).find("missing.gltf"), std::string::npos) << error_of(missing_model);
  const std::string nan_pos = write_scene("vec.json", R"({"camera": {"position": [0, "a", 0]}})");
  EXPECT_NE(error_of(nan_pos).find("camera.position[1]"), std::string::npos) << error_of(nan_pos);
}

}  // namespace
}  // namespace halogen::render
