// Stability, skin weights that do not sum to 1 (docs/STABILITY.md "Degenerate geometry"). The
// Fox's file is patched: WEIGHTS_0 scaled per vertex (x0.5, x2, x0.3, x1.7 in turn), and in a
// second copy every 25th vertex's weights set to zero. The loader renormalises weights and binds
// all-zero ones to joint 0 (gltf_loader.cpp); measured here on the loaded influences, on the
// skinned vertices and on frames mid-walk, against the original file and against skinning the
// file's weights as they are (what happens without that boundary).
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "fox_scene.h"
#include "halogen/render/image_error.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::gameplay {
namespace {

using namespace stability;
constexpr float kScales[] = {0.5f, 2.0f, 0.3f, 1.7f};

float max_distance(const std::vector<render::Vertex>& a, const std::vector<render::Vertex>& b, int skip_every = 0) {
  float worst = 0.0f;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(skip_every > 0 && i % skip_every == 0)) worst = std::max(worst, glm::distance(a[i].position, b[i].position));
  return worst;
}

int collapsed(const std::vector<render::Vertex>& v) {  // at the object's origin: a weightless vertex
  int n = 0;
  for (const render::Vertex& x : v) n += x.position == glm::vec3(0.0f) ? 1 : 0;
  return n;
}

int non_finite(const std::vector<render::Vertex>& v) {
  int n = 0;
  for (const render::Vertex& x : v)
    n += std::isfinite(x.position.x + x.position.y + x.position.z + x.normal.x + x.normal.y + x.normal.z) ? 0 : 1;
  return n;
}

class SkinWeights : public testing::VulkanTest {};

TEST_F(SkinWeights, WeightsNotSummingToOneAreRenormalisedAtTheLoaderAndFramesMatch) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "halogen_skin_weights_test";
  std::filesystem::create_directories(dir);
  const render::SceneAsset original = with_floor(render::load_gltf(render::asset_path("gltf/Fox/Fox.glb")));
  const render::SceneAsset scaled = with_floor(render::load_gltf(
      patched_fox<glm::vec4>(dir / "scaled.glb", "WEIGHTS_0", [](std::size_t v, glm::vec4 w) { return w * kScales[v % 4]; }).string()));
  const render::SceneAsset zeroed = with_floor(render::load_gltf(
      patched_fox<glm::vec4>(dir / "zeroed.glb", "WEIGHTS_0", [](std::size_t v, glm::vec4 w) { return v % 25 == 0 ? glm::vec4(0.0f) : w; })
          .string()));

  // The loaded influences.
  ASSERT_EQ(scaled.skin_vertices.size(), original.skin_vertices.size());
  float weight_error = 0.0f;
  for (std::size_t i = 0; i < original.skin_vertices.size(); ++i) {
    EXPECT_EQ(scaled.skin_vertices[i].joints, original.skin_vertices[i].joints);
    for (int k = 0; k < 4; ++k)
      weight_error = std::max(weight_error, std::abs(scaled.skin_vertices[i].weights[k] - original.skin_vertices[i].weights[k]));
  }
  int zero_bound = 0;
  for (std::size_t i = 0; i < zeroed.skin_vertices.size(); i += 25)
    zero_bound += zeroed.skin_vertices[i].weights == glm::vec4(1, 0, 0, 0) && zeroed.skin_vertices[i].joints[0] == 0;
  EXPECT_EQ(zero_bound, int((zeroed.skin_vertices.size() + 24) / 25)) << "all-zero weights bind to joint 0";
  bool warned = false;
  for (const std::string& w : zeroed.warnings)
    warned |= w.find("zeroed.glb") != std::string::npos && w.find("70 skinned vertices have no weight") != std::string::npos;
  EXPECT_TRUE(warned) << "the loader must warn, naming the file";

  // The same scaling skinned as it is (no renormalisation): the boundary's absence.
  SkinnedModel raw_scaled = make_skinned_model(original, 0);
  for (std::size_t i = 0; i < raw_scaled.influences.size(); ++i) raw_scaled.influences[i].weights *= kScales[i % 4];
  SkinnedModel raw_zeroed = make_skinned_model(original, 0);
  for (std::size_t i = 0; i < raw_zeroed.influences.size(); i += 25) raw_zeroed.influences[i].weights = glm::vec4(0.0f);

  render::PipelineCache cache(context(), "");
  render::DeferredRenderer renderer(context(), cache, {kFoxW, kFoxH});
  const auto scene = renderer.upload(original);
  const Posed base = pose(renderer, *scene, original, make_skinned_model(original, 0));
  const Posed loaded_scaled = pose(renderer, *scene, scaled, make_skinned_model(scaled, 0));
  const Posed loaded_zeroed = pose(renderer, *scene, zeroed, make_skinned_model(zeroed, 0));
  const Posed skinned_scaled = pose(renderer, *scene, original, raw_scaled);
  const Posed skinned_zeroed = pose(renderer, *scene, original, raw_zeroed);
  ASSERT_EQ(base.vertices.size(), 1728u);

  const render::FlipResult f_loaded = render::flip(base.image, loaded_scaled.image);
  const render::FlipResult f_raw = render::flip(base.image, skinned_scaled.image);
  const render::FlipResult f_zero = render::flip(base.image, loaded_zeroed.image);
  const float d_loaded = max_distance(base.vertices, loaded_scaled.vertices);
  const float d_raw = max_distance(base.vertices, skinned_scaled.vertices);
  const float d_zero_rest = max_distance(base.vertices, loaded_zeroed.vertices, 25);
  const render::FlipResult f_zero_raw = render::flip(base.image, skinned_zeroed.image);
  std::printf("skin weights scaled x0.5..x2: loaded weights within %.2e of the original's; skinned vertices within %.2e "
              "(object units, the Fox's centimetres); frame mean FLIP %.5f. Skinned as they are: vertices off by up to "
              "%.1f, mean FLIP %.4f (p99 %.3f)\n",
              weight_error, d_loaded, f_loaded.mean, d_raw, f_raw.mean, f_raw.p99);
  std::printf("every 25th vertex's weights zero: loaded %d of %d bound to joint 0, %d non-finite skinned vertices, the "
              "other vertices within %.2e, frame mean FLIP %.5f (those vertices follow the root); skinned as they are: "
              "%d collapsed to the object's origin, %d non-finite, mean FLIP %.4f\n",
              zero_bound, int((zeroed.skin_vertices.size() + 24) / 25), non_finite(loaded_zeroed.vertices), d_zero_rest,
              f_zero.mean, collapsed(skinned_zeroed.vertices), non_finite(skinned_zeroed.vertices), f_zero_raw.mean);
  EXPECT_LT(weight_error, 1e-6f);
  EXPECT_LT(d_loaded, 1e-3f);
  EXPECT_LT(f_loaded.mean, 1e-4);
  EXPECT_GT(d_raw, 5.0f) << "unnormalised weights were expected to distort the Fox";
  EXPECT_GT(f_raw.mean, 0.005);
  EXPECT_EQ(non_finite(loaded_zeroed.vertices), 0);
  EXPECT_EQ(d_zero_rest, 0.0f) << "the other vertices must not change";
  EXPECT_EQ(collapsed(loaded_zeroed.vertices), 0);
  EXPECT_EQ(collapsed(skinned_zeroed.vertices), 70) << "zero weights skinned as they are collapse to the origin";
  EXPECT_GT(f_zero_raw.mean, f_zero.mean) << "binding to joint 0 was expected to beat collapsing";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace halogen::gameplay
