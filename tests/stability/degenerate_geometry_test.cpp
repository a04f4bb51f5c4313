// Stability, degenerate geometry (docs/STABILITY.md "Degenerate geometry"). A lit floor and a
// crate; the crate then
//   - mirrored (scale -1 in x, a negative determinant): the same image as unmirrored, since the
//     box is symmetric (before the fix, back-face culling removed its front faces);
//   - squashed to zero scale: it vanishes, nothing else changes; flattened (scale 0 in one axis,
//     a singular normal matrix): no NaN;
//   - with collapsed (zero) normals and tangents and a zero-area triangle: no NaN reaches the
//     image (no pixel darker than the floor alone, where the crate is not).
#include <algorithm>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/gameplay/components.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/draw_tree.h"
#include "halogen/render/image_error.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "stability_support.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::render {
namespace {

using testing::VulkanTest;

constexpr uint32_t kW = 160, kH = 90;

struct Bench {
  PipelineCache cache;
  DeferredRenderer renderer;
  SceneAsset asset;
  uint32_t crate_mesh = 0;
  std::unique_ptr<GpuScene> scene;
  explicit Bench(const Context& ctx) : cache(ctx, ""), renderer(ctx, cache, {kW, kH}) {
    crate_mesh = stability::add_floor_and_crate(asset, glm::mat4(1.0f));
    asset.instances.pop_back();  // the crate is placed per test
    // A copy of the crate with every normal and tangent collapsed to zero and one triangle
    // collapsed to a point.
    MeshAsset broken = asset.meshes[crate_mesh];
    for (PrimitiveAsset& p : broken.primitives) {
      const auto first = static_cast<uint32_t>(p.vertex_offset), count = p.vertex_count;
      p.vertex_offset = static_cast<int32_t>(asset.vertices.size());
      for (uint32_t v = first; v < first + count; ++v) {
        Vertex copy = asset.vertices[v];
        copy.normal = glm::vec3(0.0f);
        copy.tangent = glm::vec4(0.0f);
        asset.vertices.push_back(copy);
      }
      const uint32_t first_index = static_cast<uint32_t>(asset.indices.size());
      for (uint32_t i = 0; i < p.index_count; ++i) asset.indices.push_back(asset.indices[p.first_index + i]);
      asset.indices[first_index + 1] = asset.indices[first_index];  // zero area
      asset.indices[first_index + 2] = asset.indices[first_index];
      p.first_index = first_index;
    }
    asset.meshes.push_back(broken);
    scene = renderer.upload(asset);
  }

  HostImage render(const std::vector<std::pair<uint32_t, glm::mat4>>& crates) {
    FrameDescription f;
    f.view = make_view(glm::inverse(glm::lookAt(glm::vec3(1.5f, 2.0f, 3.0f), glm::vec3(0.0f, 0.4f, 0.0f), glm::vec3(0, 1, 0))),
                       1.0f, float(kW) / float(kH), 0.1f, 50.0f);
    f.ambient = glm::vec3(0.05f);
    scene->append_draws(asset, glm::mat4(1.0f), f.opaque);  // the floor
    for (const auto& [mesh, world] : crates) {
      const std::vector<uint32_t> offsets = primitive_offsets(asset);
      for (uint32_t p = offsets[mesh]; p < offsets[mesh + 1]; ++p) {
        DrawPart part;
        part.primitive = p;
        part.material = scene->primitives()[p].material;
        part.world = part.prev_world = world;
        f.opaque.push_back(part);
      }
    }
    LocalLight light;
    light.position = {-1.0f, 2.0f, 1.5f};
    light.radius = 6.0f;
    light.intensity = 1.5f;
    f.lights.push_back(light);
    DirectionalLight sun;
    sun.direction = glm::normalize(glm::vec3(0.3f, -1.0f, -0.4f));
    sun.intensity = 0.8f;
    f.suns.push_back(sun);
    renderer.render(f, *scene);
    return renderer.read_output();
  }
};

// Pixels pure black in `image` but not in `floor_only`: what a NaN in the lighting blends to
// (every surface has ambient light; the background is black in both).
int black_pixels(const HostImage& image, const HostImage& floor_only) {
  auto black = [](const HostImage& im, std::size_t i) {
    return im.pixels[i] == std::byte{0} && im.pixels[i + 1] == std::byte{0} && im.pixels[i + 2] == std::byte{0};
  };
  int n = 0;
  for (std::size_t i = 0; i < image.pixels.size(); i += 4) n += black(image, i) && !black(floor_only, i);
  return n;
}

int darker_pixels(const HostImage& image, const HostImage& floor_only) {
  int n = 0;
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    if (i % 4 != 3 && int(uint8_t(image.pixels[i])) + 40 < int(uint8_t(floor_only.pixels[i]))) ++n;
  return n;
}

TEST_F(VulkanTest, MirroredAndCollapsedCratesRenderWithoutBreakage) {
  Bench b(context());
  const glm::mat4 at = glm::translate(glm::mat4(1.0f), {0.0f, 0.5f, 0.0f});
  const HostImage floor_only = b.render({});
  const HostImage crate = b.render({{b.crate_mesh, at}});
  const HostImage mirrored = b.render({{b.crate_mesh, at * glm::scale(glm::mat4(1.0f), {-1.0f, 1.0f, 1.0f})}});
  const FlipResult m = flip(crate, mirrored);
  std::printf("mirrored crate against the crate: mean FLIP %.5f, max difference %d/255\n", m.mean,
              max_channel_difference(crate, mirrored));
  EXPECT_LT(m.mean, 0.002) << "a mirrored transform must keep its faces (winding by the determinant)";
  EXPECT_LE(max_channel_difference(crate, mirrored), 8);
  EXPECT_NE(crate.pixels, floor_only.pixels) << "the crate is not in view";

  const HostImage gone = b.render({{b.crate_mesh, at * glm::scale(glm::mat4(1.0f), glm::vec3(0.0f))}});
  std::printf("crate scaled to 0: max difference to the floor alone %d/255\n", max_channel_difference(floor_only, gone));
  EXPECT_LE(max_channel_difference(floor_only, gone), 2) << "a zero-scale crate left something on screen";
  // Flattened to a square (scale 0 in y): its normal matrix is singular; it must still shade.
  const HostImage flat = b.render({{b.crate_mesh, at * glm::scale(glm::mat4(1.0f), {1.0f, 0.0f, 1.0f})}});
  std::printf("crate flattened (scale y 0): %d black pixels\n", black_pixels(flat, floor_only));
  EXPECT_EQ(black_pixels(flat, floor_only), 0);

  const HostImage broken = b.render({{b.crate_mesh + 1, at}});
  const int dark = darker_pixels(broken, floor_only), dark_crate = darker_pixels(crate, floor_only);
  std::printf("crate with zero normals and tangents: %d pixels much darker than the floor (the intact crate: %d)\n", dark,
              dark_crate);
  // Its faces are shaded with a normal facing the camera instead of NaN (black): no more dark
  // pixels than the intact crate's own shadowed faces.
  EXPECT_LE(dark, dark_crate + 20);
  EXPECT_EQ(black_pixels(broken, floor_only), 0) << "NaN shades black";
  EXPECT_NE(broken.pixels, floor_only.pixels) << "the broken crate was not drawn";
  // (lavapipe's normalize of a zero vector gives zero, not NaN, so this case passes there even
  // without material.glsl's guard; the GLSL result is undefined and NaN on most GPUs.)
}

// Non-unit quaternions: gameplay::to_matrix normalises the Transform's rotation (and takes a
// zero one as no rotation). The crate turned by q, 2 q and q / 2 renders the same; the matrix
// glm::mat4_cast makes of 2 q or q / 2 directly ((1 - s^2) I + s^2 R) turns it by another angle
// and scales it.
TEST_F(VulkanTest, NonUnitQuaternionsTurnTheCrateLikeTheUnitOne) {
  Bench b(context());
  const glm::quat q = glm::angleAxis(0.6f, glm::normalize(glm::vec3(0.3f, 1.0f, 0.2f)));
  auto placed = [](glm::quat rotation) {
    gameplay::Transform t;
    t.position = {0.0, 0.5, 0.0};
    t.rotation = rotation;
    return glm::mat4(gameplay::to_matrix(t));
  };
  const HostImage unit = b.render({{b.crate_mesh, placed(q)}});
  double worst_normalised = 0.0, best_raw = 1.0;
  for (float s : {2.0f, 0.5f, 1.001f}) {
    const HostImage normalised = b.render({{b.crate_mesh, placed(q * s)}});
    const HostImage raw = b.render({{b.crate_mesh, glm::translate(glm::mat4(1.0f), {0.0f, 0.5f, 0.0f}) * glm::mat4_cast(q * s)}});
    const FlipResult n = flip(unit, normalised), r = flip(unit, raw);
    const glm::mat3 m = glm::mat3_cast(q * s);
    float shortest = 1e9f, longest = 0.0f;  // the raw matrix's axes: 1 for a rotation
    for (int c = 0; c < 3; ++c) {
      shortest = std::min(shortest, glm::length(m[c]));
      longest = std::max(longest, glm::length(m[c]));
    }
    std::printf("quaternion of length %.3f: normalised mean FLIP %.5f (max %d/255); mat4_cast as it is: axes %.3f..%.3f "
                "long, mean FLIP %.5f\n",
                s, n.mean, max_channel_difference(unit, normalised), shortest, longest, r.mean);
    worst_normalised = std::max(worst_normalised, n.mean);
    if (s != 1.001f) best_raw = std::min(best_raw, r.mean);
  }
  const HostImage zero = b.render({{b.crate_mesh, placed(glm::quat(0.0f, 0.0f, 0.0f, 0.0f))}});
  const HostImage unturned = b.render({{b.crate_mesh, placed(glm::quat(1.0f, 0.0f, 0.0f, 0.0f))}});
  EXPECT_EQ(max_channel_difference(zero, unturned), 0) << "a zero quaternion is no rotation";
  EXPECT_LT(worst_normalised, 1e-4);
  EXPECT_GT(best_raw, 0.001) << "mat4_cast of a non-unit quaternion was expected to distort the crate";
}

}  // namespace
}  // namespace halogen::render
