// Helpers shared by the stability suite's render cases: the floor-and-crate scene several of
// them light, and the scan for NaN and infinities in the reference precision's targets.
#pragma once

#include <cmath>
#include <cstring>

#include <glm/gtc/packing.hpp>

#include "halogen/render/deferred_renderer.h"
#include "halogen/render/procedural.h"

namespace halogen::render::stability {

// A 20 m grey floor and a 1 m wood crate at `crate_world` (one instance each, default
// metallic-roughness materials but the colours and roughness). Returns the crate's mesh.
inline uint32_t add_floor_and_crate(SceneAsset& asset, const glm::mat4& crate_world) {
  MaterialAsset grey;
  grey.base_color = glm::vec4(0.7f, 0.7f, 0.7f, 1.0f);
  grey.roughness = 0.5f;
  add_plane(asset, 20.0f, glm::mat4(1.0f), add_material(asset, grey));
  MaterialAsset wood = grey;
  wood.base_color = glm::vec4(0.6f, 0.4f, 0.2f, 1.0f);
  return add_box(asset, glm::vec3(0.5f), crate_world, add_material(asset, wood));
}

// Non-finite texels of the last frame's RT0 (RGBA16F) and RT1 (RG32F) in the reference
// precision, where a NaN or an infinity that reached a render target stays (RGBA8 would clamp it).
inline int non_finite_texels(DeferredRenderer& renderer) {
  int n = 0;
  const HostImage rt0 = renderer.read_gbuffer(0);
  for (std::size_t i = 0; i + 2 <= rt0.pixels.size(); i += 2) {
    uint16_t half;
    std::memcpy(&half, &rt0.pixels[i], 2);
    n += std::isfinite(glm::unpackHalf1x16(half)) ? 0 : 1;
  }
  const HostImage rt1 = renderer.read_gbuffer(1);
  for (std::size_t i = 0; i + 4 <= rt1.pixels.size(); i += 4) {
    float f;
    std::memcpy(&f, &rt1.pixels[i], 4);
    n += std::isfinite(f) ? 0 : 1;
  }
  return n;
}

}  // namespace halogen::render::stability
