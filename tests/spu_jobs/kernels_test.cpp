// The benchmark kernels tested alone (plain spans in and out), then split by parallel_for:
// the split result must equal the serial one byte for byte.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "halogen/spu_jobs/spu_jobs.h"
#include "kernels.h"
#include "test_config.h"

namespace halogen::jobs {
namespace {

using namespace kernels;

TEST(Kernels, CullKeepsSpheresInsideAndTouchingAndDropsOnesBehindOrFarAway) {
  const Frustum f = frustum_from_matrix(perspective(1.5708f, 1.0f, 0.1f, 100.0f));
  const std::vector<Sphere> spheres{
      {0, 0, -10, 1},     // straight ahead
      {0, 0, 10, 1},      // behind the camera
      {0, 0, -200, 1},    // beyond far
      {0, 0, -200, 150},  // beyond far but large enough to reach in
      {50, 0, -10, 1},    // far off to the right (90 degree fov: x must be < 10)
      {10.5f, 0, -10, 1}, // just outside the right plane but its radius touches
  };
  std::vector<std::uint8_t> visible(spheres.size(), 7);
  cull_spheres(f, spheres, visible);
  EXPECT_EQ(visible, (std::vector<std::uint8_t>{1, 0, 0, 1, 0, 1}));
}

Mat4 translation(float x, float y, float z) {
  Mat4 m{};
  m.m[0] = m.m[5] = m.m[10] = m.m[15] = 1.0f;
  m.m[12] = x;
  m.m[13] = y;
  m.m[14] = z;
  return m;
}

TEST(Kernels, SkinBlendsTranslationsByWeightAndKeepsNormalsUnit) {
  const std::vector<Mat4> palette{translation(0, 0, 0), translation(10, 0, 0), translation(0, 4, 0),
                                  translation(0, 0, -8)};
  const std::vector<SkinVertex> in{
      {{1, 2, 3}, {0, 0, 1}, {1, 0, 0, 0}, {1, 0, 0, 0}},
      {{0, 0, 0}, {0, 1, 0}, {1, 2, 3, 0}, {0.5f, 0.25f, 0.25f, 0}},
  };
  std::vector<SkinnedVertex> out(2);
  skin_vertices(palette, in, out);
  EXPECT_FLOAT_EQ(out[0].position[0], 11.0f);
  EXPECT_FLOAT_EQ(out[0].position[1], 2.0f);
  EXPECT_FLOAT_EQ(out[0].position[2], 3.0f);
  EXPECT_FLOAT_EQ(out[1].position[0], 5.0f);
  EXPECT_FLOAT_EQ(out[1].position[1], 1.0f);
  EXPECT_FLOAT_EQ(out[1].position[2], -2.0f);
  EXPECT_FLOAT_EQ(out[1].normal[1], 1.0f);
}

TEST(Kernels, ParallelCullAndSkinMatchSerialByteForByte) {
  std::vector<Sphere> spheres(50'000);
  std::uint32_t seed = 7;
  auto rnd = [&] {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<float>(seed >> 8) / 16777216.0f;
  };
  for (Sphere& s : spheres) s = {rnd() * 200 - 100, rnd() * 200 - 100, rnd() * 200 - 100, rnd() * 3};
  std::vector<Mat4> palette(64);
  for (std::size_t j = 0; j < palette.size(); ++j) palette[j] = translation(rnd(), rnd(), rnd());
  std::vector<SkinVertex> verts(20'000);
  for (SkinVertex& v : verts) {
    v = {{rnd(), rnd(), rnd()}, {0, 0, 1}, {std::uint16_t(seed % 64), std::uint16_t((seed >> 6) % 64),
          std::uint16_t((seed >> 12) % 64), std::uint16_t((seed >> 18) % 64)}, {0.4f, 0.3f, 0.2f, 0.1f}};
    rnd();
  }
  const Frustum f = frustum_from_matrix(perspective(1.0f, 1.6f, 0.1f, 80.0f));
  std::vector<std::uint8_t> serial_visible(spheres.size()), parallel_visible(spheres.size());
  std::vector<SkinnedVertex> serial_skin(verts.size()), parallel_skin(verts.size());
  cull_spheres(f, spheres, serial_visible);
  skin_vertices(palette, verts, serial_skin);

  JobScheduler scheduler(test::config_with(4));
  EXPECT_TRUE(scheduler.run_main([&] {
                EXPECT_TRUE(parallel_for(scheduler, 0, spheres.size(), 1024, [&](std::size_t a, std::size_t b) {
                              cull_spheres(f, std::span(spheres).subspan(a, b - a),
                                           std::span(parallel_visible).subspan(a, b - a));
                            }).ok());
                EXPECT_TRUE(parallel_for(scheduler, 0, verts.size(), 512, [&](std::size_t a, std::size_t b) {
                              skin_vertices(palette, std::span(verts).subspan(a, b - a),
                                            std::span(parallel_skin).subspan(a, b - a));
                            }).ok());
              }).ok());
  EXPECT_EQ(serial_visible, parallel_visible);
  EXPECT_EQ(std::memcmp(serial_skin.data(), parallel_skin.data(), serial_skin.size() * sizeof(SkinnedVertex)), 0);
}

}  // namespace
}  // namespace halogen::jobs
