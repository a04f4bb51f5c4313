// What the pre-baked light's device tests share (ibl_render_test.cpp, lightmap_render_test.cpp):
// a matte material, an output pixel's display values, and a renderer fixture.
#pragma once

#include <cstddef>
#include <cstdint>

#include <glm/glm.hpp>

#include "halogen/render/deferred_renderer.h"
#include "halogen/render/host_image.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/scene_asset.h"

namespace halogen::render::ibl_test {

inline MaterialAsset matte(glm::vec3 color) {
  MaterialAsset m;
  m.base_color = glm::vec4(color, 1.0f);
  m.metallic = 0.0f;
  m.roughness = 0.9f;
  return m;
}

// The display value (0..1, sRGB as stored) of pixel (x, y) of an RGBA8 image.
inline glm::vec3 pixel(const HostImage& img, uint32_t x, uint32_t y) {
  const std::byte* p = img.pixels.data() + (std::size_t(y) * img.width + x) * 4;
  return glm::vec3(std::to_integer<int>(p[0]), std::to_integer<int>(p[1]), std::to_integer<int>(p[2])) / 255.0f;
}

struct Fixture {
  PipelineCache cache;
  DeferredRenderer renderer;
  Fixture(const Context& ctx, uint32_t w, uint32_t h) : cache(ctx, ""), renderer(ctx, cache, {w, h}) {}
};

}  // namespace halogen::render::ibl_test
