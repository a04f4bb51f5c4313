// See ibl.h.
#include "halogen/render/ibl.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "halogen/render/shared/gbuffer_encoding.h"
#include "halogen/render/srgb.h"

namespace halogen::render {

namespace {

// Per texel of the map, the basis at its centre's direction times the cosine lobe's band
// weights (sh_cosine_mean's), so a texel is nine multiply-adds per channel.
struct MapBasis {
  std::array<std::array<float, kShCoefficients>, kIblMapTexels> w;
  MapBasis() {
    constexpr float kBand[kShCoefficients] = {1.0f, 2.0f / 3.0f, 2.0f / 3.0f, 2.0f / 3.0f, 0.25f, 0.25f, 0.25f, 0.25f, 0.25f};
    for (uint32_t i = 0; i < kIblMapTexels; ++i) {
      const auto y = sh_basis(ibl_map_direction(i % kIblMapSize, i / kIblMapSize));
      for (int k = 0; k < kShCoefficients; ++k) w[i][k] = y[k] * kBand[k];
    }
  }
};

glm::vec3 texel(const IblMap& map, uint32_t x, uint32_t y) {
  const uint32_t t = map[y * kIblMapSize + x];
  return {srgb8_to_linear(uint8_t(t)), srgb8_to_linear(uint8_t(t >> 8)), srgb8_to_linear(uint8_t(t >> 16))};
}

double distance2(const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 d = a - b;
  return glm::dot(d, d);
}

}  // namespace

glm::vec3 ibl_map_direction(uint32_t x, uint32_t y) {
  const glm::vec2 e((float(x) + 0.5f) / float(kIblMapSize) * 2.0f - 1.0f,
                    (float(y) + 0.5f) / float(kIblMapSize) * 2.0f - 1.0f);
  return encoding::decode_normal_octahedral(e);
}

IblMap encode_ibl_map(const Sh9& view_sh) {
  static const MapBasis basis;
  IblMap map{};
  for (uint32_t i = 0; i < kIblMapTexels; ++i) {
    glm::vec3 v(0.0f);
    for (int k = 0; k < kShCoefficients; ++k) v += view_sh.c[k] * basis.w[i][k];
    v = glm::max(v, glm::vec3(0.0f)) / kIblRange;
    map[i] = uint32_t(linear_to_srgb8(v.r)) | uint32_t(linear_to_srgb8(v.g)) << 8 | uint32_t(linear_to_srgb8(v.b)) << 16 |
             0xFFu << 24;
  }
  return map;
}

glm::vec3 sample_ibl_map(const IblMap& map, const glm::vec3& n) {
  // The shader's arithmetic (gbuffer.frag, ibl_map_light): texel space, clamped to the centres.
  const glm::vec2 uv = encoding::encode_normal_octahedral(n) * 0.5f + 0.5f;
  const glm::vec2 t = glm::clamp(uv * float(kIblMapSize) - 0.5f, glm::vec2(0.0f), glm::vec2(float(kIblMapSize - 1)));
  const uint32_t x0 = std::min(uint32_t(t.x), kIblMapSize - 2), y0 = std::min(uint32_t(t.y), kIblMapSize - 2);
  const float fx = t.x - float(x0), fy = t.y - float(y0);
  const glm::vec3 top = glm::mix(texel(map, x0, y0), texel(map, x0 + 1, y0), fx);
  const glm::vec3 bottom = glm::mix(texel(map, x0, y0 + 1), texel(map, x0 + 1, y0 + 1), fx);
  return glm::mix(top, bottom, fy) * kIblRange;
}

void ProbeIndex::build(std::span<const ProbeSite> sites) {
  sites_.assign(sites.begin(), sites.end());
  nodes_.clear();
  nodes_.reserve(sites_.size());
  scratch_.resize(sites_.size());
  for (uint32_t i = 0; i < scratch_.size(); ++i) scratch_[i] = i;
  root_ = scratch_.empty() ? ~0u : build_range(scratch_.data(), scratch_.data() + scratch_.size(), 0);
}

uint32_t ProbeIndex::build_range(uint32_t* first, uint32_t* last, int depth) {
  if (first == last) return ~0u;
  // Split on the axis of the largest extent (a level's probes are a flat grid: cycling the
  // axes would split on height, where there is nothing to split, a third of the time).
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (const uint32_t* i = first; i != last; ++i) lo = glm::min(lo, sites_[*i].position), hi = glm::max(hi, sites_[*i].position);
  const glm::dvec3 extent = hi - lo;
  const uint8_t axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
  uint32_t* mid = first + (last - first) / 2;
  std::nth_element(first, mid, last, [&](uint32_t a, uint32_t b) {
    const double pa = sites_[a].position[axis], pb = sites_[b].position[axis];
    return pa < pb || (pa == pb && a < b);
  });
  const uint32_t node = static_cast<uint32_t>(nodes_.size());
  nodes_.push_back({*mid, axis});
  const uint32_t left = build_range(first, mid, depth + 1);
  const uint32_t right = build_range(mid + 1, last, depth + 1);
  nodes_[node].left = left;
  nodes_[node].right = right;
  return node;
}

uint32_t ProbeIndex::nearest(const glm::dvec3& p, uint32_t k, ProbeHit* out) const {
  k = std::min(k, 8u);
  if (k == 0 || root_ == ~0u) return 0;
  // `best` kept sorted by (squared distance, index); the stack holds nodes still to visit.
  struct Best {
    double d2;
    uint32_t probe;
  };
  Best best[8];
  uint32_t found = 0;
  auto before = [](const Best& a, const Best& b) { return a.d2 < b.d2 || (a.d2 == b.d2 && a.probe < b.probe); };
  auto offer = [&](uint32_t site) {
    const Best b{distance2(p, sites_[site].position), site};
    if (found == k && !before(b, best[k - 1])) return;
    uint32_t i = found < k ? found++ : k - 1;
    while (i > 0 && before(b, best[i - 1])) best[i] = best[i - 1], --i;
    best[i] = b;
  };
  struct Pending {
    uint32_t node;
    double plane2;  // squared distance from p to the node's region
  };
  Pending stack[64];
  uint32_t top = 0;
  stack[top++] = {root_, 0.0};
  while (top > 0) {
    const Pending visit = stack[--top];
    if (visit.node == ~0u) continue;
    if (found == k && visit.plane2 > best[k - 1].d2) continue;
    const Node& n = nodes_[visit.node];
    offer(n.site);
    const double delta = p[n.axis] - sites_[n.site].position[n.axis];
    const uint32_t near_side = delta < 0.0 ? n.left : n.right;
    const uint32_t far_side = delta < 0.0 ? n.right : n.left;
    // The far side first onto the stack, so the near side is searched first. Depth is at most
    // log2(probes) + 1, and each level pushes two: 64 entries hold 2^31 probes.
    stack[top++] = {far_side, std::max(visit.plane2, delta * delta)};
    stack[top++] = {near_side, visit.plane2};
  }
  for (uint32_t i = 0; i < found; ++i) out[i] = {best[i].probe, std::sqrt(best[i].d2)};
  return found;
}

ProbeBlend blend_probes(std::span<const ProbeHit> hits, const ProbeIndex& index) {
  ProbeBlend blend;
  const std::size_t n = std::min<std::size_t>(hits.size(), kIblProbes);
  const double inv_fifth = hits.size() > kIblProbes ? 1.0 / std::max(hits[kIblProbes].distance, 0.01) : 0.0;
  double total = kIblAmbientWeight;
  double w[kIblProbes] = {};
  for (std::size_t i = 0; i < n; ++i) {
    const double r = std::max(double(index.site(hits[i].probe).radius), 1e-6);
    const double x = std::min(hits[i].distance / r, 1.0);
    const double falloff = (1.0 - x * x) * (1.0 - x * x);
    w[i] = falloff * std::max(1.0 / std::max(hits[i].distance, 0.01) - inv_fifth, 0.0);
    total += w[i];
  }
  for (std::size_t i = 0; i < n; ++i) {
    blend.probe[blend.count] = hits[i].probe;
    blend.weight[blend.count] = float(w[i] / total);
    ++blend.count;
  }
  blend.ambient = float(kIblAmbientWeight / total);
  return blend;
}

}  // namespace halogen::render
