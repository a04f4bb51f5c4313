// render::ModelCache: a model loads once while its files are unchanged; a changed buffer or
// image, another strictness, or a refused file loads (or refuses) anew; load_scene_file shares it.
#include <chrono>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "halogen/render/error.h"
#include "halogen/render/model_cache.h"
#include "halogen/render/scene_description.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/testing/golden.h"

namespace halogen::render {
namespace {

namespace fs = std::filesystem;

// A copy of the FlightHelmet (a .gltf with an external buffer and 15 textures) to edit.
fs::path helmet_copy(const std::string& name) {
  const fs::path dir = fs::path(testing::test_output_dir()) / "model_cache" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path src = fs::path(render::asset_path("gltf/FlightHelmet/FlightHelmet.gltf")).parent_path();
  for (const auto& e : fs::directory_iterator(src)) fs::copy_file(e.path(), dir / e.path().filename());
  return dir / "FlightHelmet.gltf";
}

void touch(const fs::path& file) {
  fs::last_write_time(file, fs::last_write_time(file) + std::chrono::seconds(2));
}

TEST(ModelCache, AModelLoadsOnceAndRecordsEveryFileItRead) {
  const fs::path model = helmet_copy("once");
  ModelCache cache;
  const auto first = cache.load(model.string());
  const auto second = cache.load(model.string());
  EXPECT_EQ(first.get(), second.get());
  EXPECT_EQ(cache.loads(), 1u);
  EXPECT_EQ(cache.hits(), 1u);
  ASSERT_EQ(first->files_read.size(), 1u + 1u + 15u);  // the model, its buffer, its textures
  EXPECT_EQ(fs::path(first->files_read[0]), model);
  EXPECT_EQ(first->meshes.size(), 6u);
}

TEST(ModelCache, AChangedBufferOrImageLoadsTheModelAgain) {
  const fs::path model = helmet_copy("changed");
  ModelCache cache;
  const auto first = cache.load(model.string());
  touch(model.parent_path() / "FlightHelmet_Materials_LensesMat_Normal.png");
  const auto after_image = cache.load(model.string());
  EXPECT_NE(first.get(), after_image.get());
  touch(model.parent_path() / "FlightHelmet.bin");
  const auto after_buffer = cache.load(model.string());
  EXPECT_NE(after_image.get(), after_buffer.get());
  EXPECT_EQ(cache.loads(), 3u);
  EXPECT_EQ(cache.hits(), 0u);
  EXPECT_EQ(cache.size(), 1u);  // each load replaced the stale entry
}

TEST(ModelCache, StrictAndLenientAreKeptApartAndARefusedModelIsNotKept) {
  const fs::path model = helmet_copy("refused");
  ModelCache cache;
  cache.load(model.string());
  cache.load(model.string(), GltfOptions{true});
  EXPECT_EQ(cache.size(), 2u);
  EXPECT_EQ(cache.loads(), 2u);

  fs::remove(model.parent_path() / "FlightHelmet.bin");  // the buffer gone: refused in both modes
  EXPECT_THROW(cache.load(model.string()), Error);
  EXPECT_EQ(cache.loads(), 2u);
  fs::copy_file(fs::path(render::asset_path("gltf/FlightHelmet/FlightHelmet.bin")), model.parent_path() / "FlightHelmet.bin");
  EXPECT_EQ(cache.load(model.string())->meshes.size(), 6u);
  EXPECT_EQ(cache.loads(), 3u);
}

TEST(ModelCache, ASceneFileLoadedTwiceDecodesItsModelsOnceAndGivesTheSameScene) {
  const std::string file = render::asset_path("scenes/helmet_room.json");
  ModelCache cache;
  const LoadedScene a = load_scene_file(file, {}, &cache);
  const uint64_t loads = cache.loads();
  ASSERT_GT(loads, 0u);
  const LoadedScene b = load_scene_file(file, {}, &cache);
  EXPECT_EQ(cache.loads(), loads);
  EXPECT_EQ(cache.hits(), loads);
  const LoadedScene plain = load_scene_file(file);
  EXPECT_EQ(b.asset.instances.size(), plain.asset.instances.size());
  EXPECT_EQ(b.asset.vertices.size(), plain.asset.vertices.size());
  EXPECT_EQ(b.asset.indices, plain.asset.indices);
  EXPECT_EQ(b.asset.files_read, plain.asset.files_read);
}

}  // namespace
}  // namespace halogen::render
