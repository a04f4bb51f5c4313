// Image-based lighting for dynamic objects (the talk: "artist placed light probes ... updated
// per frame for each object: blend four closest SHs based on distance, rotate into view space,
// encode into 8x8 envmap IBL texture, dynamic range [0..2]"). Plain data, no Vulkan: the probe
// index (a k-d tree, so an object finds its nearest probes without a scan of all of them), the
// blend weights, and the 8x8 map's encoding and the lookup the geometry pass makes into it.
// The extraction's IBL job (gameplay/extraction.h) runs these per object; the renderer uploads
// the maps into one atlas (docs/RENDERING.md "Pre-baked light").
//
// The map: octahedral over the whole sphere of view-space directions (the G-buffer's normal
// encoding, gbuffer_encoding.h: encode_normal_octahedral), 8x8 texels, each the cosine-weighted
// mean radiance (sh_cosine_mean: what a surface of albedo 1 sends back) around its centre's
// direction, stored halved in sRGB RGBA8 (range [0..2], 8-bit steps finest in the dark). A
// normal facing the camera lands in the map's middle diamond, where bilinear lookups never
// reach the clamped border; the border only serves normals facing away from the view.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "halogen/render/sh.h"

namespace halogen::render {

constexpr uint32_t kIblMapSize = 8;
constexpr uint32_t kIblMapTexels = kIblMapSize * kIblMapSize;
constexpr float kIblRange = 2.0f;
using IblMap = std::array<uint32_t, kIblMapTexels>;  // RGBA8 sRGB, R in the low byte, row-major

// The view-space direction at texel (x, y)'s centre.
glm::vec3 ibl_map_direction(uint32_t x, uint32_t y);
// `view_sh` (the blended probes in view space) as the map.
IblMap encode_ibl_map(const Sh9& view_sh);
// What the geometry pass reads for view-space normal `n`: the bilinear lookup between texel
// centres, clamped to the map's own texels (its neighbours in the atlas are other objects').
glm::vec3 sample_ibl_map(const IblMap& map, const glm::vec3& n);

// One probe as the index holds it.
struct ProbeSite {
  glm::dvec3 position{0.0};
  float radius = 4.0f;  // metres of influence
};

// A probe found near a point: its index in the sites the index was built from, and distance.
struct ProbeHit {
  uint32_t probe = 0;
  double distance = 0.0;
};

// A k-d tree over probe positions (median splits, built once per change of the probes):
// nearest() visits O(log n) nodes for a well-spread set. Ties in distance go to the lower
// probe index, so every query has one answer whatever the build order.
class ProbeIndex {
 public:
  void build(std::span<const ProbeSite> sites);
  std::size_t size() const { return sites_.size(); }
  const ProbeSite& site(uint32_t i) const { return sites_[i]; }
  // The up-to-`k` nearest probes to `p` (k at most 8), nearest first, into `out`; their count.
  uint32_t nearest(const glm::dvec3& p, uint32_t k, ProbeHit* out) const;

 private:
  struct Node {
    uint32_t site;   // the splitting probe
    uint8_t axis;    // 0, 1, 2
    uint32_t left = ~0u, right = ~0u;
  };
  uint32_t build_range(uint32_t* first, uint32_t* last, int depth);
  std::vector<ProbeSite> sites_;
  std::vector<Node> nodes_;
  std::vector<uint32_t> scratch_;
  uint32_t root_ = ~0u;
};

// The blend of an object's probes: the talk's four closest, weighted by distance so the light
// is continuous as the object moves (docs/RENDERING.md "Pre-baked light"):
//   w_i = falloff(d_i / r_i) * (1 / max(d_i, 1 cm) - 1 / d_5)      i = 1..4, nearest first
// d_5 the fifth-nearest probe's distance (infinite with fewer probes): a probe's weight is zero
// exactly when a fifth one overtakes it, so the set of four changes without a step. falloff
// = (1 - x^2)^2 on [0, 1], 0 beyond: a probe's light ends smoothly at its radius. The ambient
// term takes weight kIblAmbientWeight (per metre), which keeps the sum above zero (so the blend
// stays continuous where an object leaves every probe's reach) and is 0.5 % of one probe's
// weight at 1 m with the next at 2 m.
constexpr uint32_t kIblProbes = 4;
constexpr float kIblAmbientWeight = 0.0025f;
struct ProbeBlend {
  std::array<uint32_t, kIblProbes> probe{};
  std::array<float, kIblProbes> weight{};  // normalised with `ambient`: they sum to 1
  float ambient = 1.0f;
  uint32_t count = 0;
};
// `hits` nearest first, up to kIblProbes + 1 of them (ProbeIndex::nearest).
ProbeBlend blend_probes(std::span<const ProbeHit> hits, const ProbeIndex& index);

}  // namespace halogen::render
