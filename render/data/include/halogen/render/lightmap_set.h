// LightmapSet: a level's baked lightmaps in memory, as the renderer will draw them (issue 21:
// lightmaps and per-texel sun occlusion in the geometry pass). Plain data, no Vulkan: the
// pages (RGBA32F: RGB the light reaching the surface in the renderer's units, A the sun
// occlusion, docs/BAKING.md) and, per lightmapped part of a SceneAsset instance, where each
// of its triangles' corners lies on which page. The bake library fills it from
// `<level>.lightmap.json` and its pages when their content hash matches the level
// (bake::load_level_lightmaps); the sandbox keeps it in its Level. sample() is the bilinear
// lookup a sampler with clamp-to-edge does, for tests and the CPU side.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "halogen/render/host_image.h"

namespace halogen::render {

struct LightmapPart {
  uint32_t instance = 0;   // SceneAsset::instances index
  uint32_t primitive = 0;  // within the instance's mesh
  // Per triangle of the primitive (its index order): the page, and its three corners' UVs,
  // normalised to the page ([0, 1], texel centres at (i + 0.5) / size). A triangle no chart
  // holds has page kNoPage.
  static constexpr uint32_t kNoPage = ~0u;
  std::vector<uint32_t> triangle_page;
  std::vector<glm::vec2> corner_uv;  // 3 per triangle
  // The same per vertex of the primitive, where every corner at a vertex agrees (a box's faces
  // have vertices of their own, so a box always does); empty where they do not (a seam shares
  // a vertex between charts: the renderer then needs the corners split).
  std::vector<glm::vec2> vertex_uv;
  std::vector<uint32_t> vertex_page;
};

struct LightmapSet {
  uint32_t page_size = 0;
  std::vector<HostImage> pages;  // RGBA32F, page_size square
  std::vector<LightmapPart> parts;
  bool empty() const { return pages.empty(); }
  // Bilinear between texel centres, clamped to the page's edge. (0, 0, 0, 1) for a page that
  // does not exist.
  glm::vec4 sample(uint32_t page, glm::vec2 uv) const;
  std::size_t bytes() const;  // the pages' pixels
};

}  // namespace halogen::render
