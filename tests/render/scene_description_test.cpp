// Scene description files: the example loads whole; broken files name the file and the field.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "halogen/render/scene_description.h"
#include "halogen/render/vk_check.h"
#include "halogen/sandbox/smoke.h"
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
  const LoadedScene s = load_scene_file(sandbox::asset_path("scenes/helmet_room.json"));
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

TEST(SceneDescription, BrokenFilesNameTheFileAndTheField) {
  EXPECT_NE(error_of("/nonexistent/scene.json").find("/nonexistent/scene.json"), std::string::npos);
  const std::string bad_json = write_scene("bad.json", "{ \"lights\": [ ");
  EXPECT_NE(error_of(bad_json).find("not valid JSON"), std::string::npos) << error_of(bad_json);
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
