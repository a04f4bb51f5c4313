// See lightmap.h.
#include "halogen/bake/lightmap.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>
#include <string>

#include "direct_light.h"
#include "halogen/bake/error.h"
#include "halogen/bake/tiles.h"

namespace halogen::bake {
namespace {

// Union-find over a part's triangles.
uint32_t find(std::vector<uint32_t>& parent, uint32_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

struct ChartBuild {
  std::vector<uint32_t> triangles;  // of one part
  uint32_t part = 0;
  glm::vec3 normal{0.0f};
  std::vector<std::array<glm::vec2, 3>> uv;  // chart-local texels, before packing
  glm::uvec2 size{0};
};

// A part with TEXCOORD_1 (a glTF model's lightmap UVs): one chart holding all of it, the UV
// square scaled so that its triangles get `texels_per_metre` on average (the world area over
// the UV area), or less where that would not fit a page. Nothing (a warning instead) when the
// UVs leave [0, 1] or cover no area: the caller falls back to charts of its own.
std::optional<ChartBuild> texcoord1_chart(const TraceScene& scene, uint32_t part, const std::vector<glm::vec2>& uv1,
                                          const LightmapSettings& settings, std::vector<std::string>& warnings) {
  const uint32_t n = scene.part_triangles(part);
  const std::string name = "lightmap: part " + std::to_string(part) + "'s TEXCOORD_1 ";
  for (const glm::vec2& uv : uv1)
    if (!(uv.x >= 0.0f && uv.x <= 1.0f && uv.y >= 0.0f && uv.y <= 1.0f)) {
      char text[96];
      std::snprintf(text, sizeof text, "leaves [0, 1] (%g, %g)", double(uv.x), double(uv.y));
      warnings.push_back(name + text + "; charted from its triangles instead");
      return std::nullopt;
    }
  ChartBuild c;
  c.part = part;
  double world_area = 0.0, uv_area = 0.0;
  for (uint32_t t = 0; t < n; ++t) {
    const auto p = scene.triangle_positions(part, t);
    const float area = 0.5f * glm::length(glm::cross(p[1] - p[0], p[2] - p[0]));
    if (!std::isfinite(area) || !(area > 1e-12f)) continue;  // never hit: no texels
    const auto idx = scene.triangle_indices(part, t);
    const glm::vec2 a = uv1[idx[0]], b = uv1[idx[1]], d = uv1[idx[2]];
    world_area += area;
    uv_area += 0.5 * std::abs(double((b - a).x) * (d - a).y - double((b - a).y) * (d - a).x);
    c.triangles.push_back(t);
  }
  if (!(uv_area > 1e-12)) {
    warnings.push_back(name + "covers no area; charted from its triangles instead");
    return std::nullopt;
  }
  const float limit = float(settings.page_size - 2 * settings.padding - 1);
  const float side = std::clamp(float(std::sqrt(world_area / uv_area)) * settings.texels_per_metre, 1.0f, limit);
  c.size = glm::uvec2(uint32_t(std::ceil(side)) + 2 * settings.padding + 1);
  for (uint32_t t : c.triangles) {
    const auto idx = scene.triangle_indices(part, t);
    std::array<glm::vec2, 3> uv;
    for (int k = 0; k < 3; ++k) uv[k] = uv1[idx[k]] * side + glm::vec2(float(settings.padding) + 0.5f);
    c.uv.push_back(uv);
  }
  return c;
}

// A part's planar charts: edge-connected triangles whose normals agree.
std::vector<ChartBuild> part_charts(const TraceScene& scene, uint32_t part, const LightmapSettings& settings,
                                    std::vector<std::string>& warnings) {
  if (const std::vector<glm::vec2>* uv1 = scene.lightmap_uvs(part))
    if (std::optional<ChartBuild> c = texcoord1_chart(scene, part, *uv1, settings, warnings)) return {std::move(*c)};
  const uint32_t n = scene.part_triangles(part);
  std::vector<glm::vec3> normals(n);
  std::vector<bool> usable(n);
  for (uint32_t t = 0; t < n; ++t) {
    const auto p = scene.triangle_positions(part, t);
    const glm::vec3 c = glm::cross(p[1] - p[0], p[2] - p[0]);
    const float len = glm::length(c);
    usable[t] = std::isfinite(len) && len > 1e-12f;
    normals[t] = usable[t] ? c / len : glm::vec3(0.0f);
  }
  std::vector<uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> edges;  // undirected edge -> first triangle seen
  for (uint32_t t = 0; t < n; ++t) {
    if (!usable[t]) continue;
    const auto idx = scene.triangle_indices(part, t);
    for (int e = 0; e < 3; ++e) {
      const auto key = std::minmax(idx[e], idx[(e + 1) % 3]);
      const auto [it, inserted] = edges.emplace(std::pair{key.first, key.second}, t);
      if (!inserted && glm::dot(normals[it->second], normals[t]) > 0.9999f) parent[find(parent, t)] = find(parent, it->second);
    }
  }
  std::map<uint32_t, std::size_t> chart_of_root;
  std::vector<ChartBuild> charts;
  for (uint32_t t = 0; t < n; ++t) {
    if (!usable[t]) continue;
    const uint32_t root = find(parent, t);
    auto [it, inserted] = chart_of_root.emplace(root, charts.size());
    if (inserted) charts.push_back({{}, part, normals[root], {}, {}});
    charts[it->second].triangles.push_back(t);
  }
  const float limit = float(settings.page_size - 2 * settings.padding);
  for (ChartBuild& c : charts) {
    const glm::vec3 axis = std::abs(c.normal.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const glm::vec3 tu = glm::normalize(glm::cross(axis, c.normal)), tv = glm::cross(c.normal, tu);
    glm::vec2 lo(INFINITY), hi(-INFINITY);
    std::vector<std::array<glm::vec2, 3>> metres;
    for (uint32_t t : c.triangles) {
      const auto p = scene.triangle_positions(part, t);
      std::array<glm::vec2, 3> q;
      for (int k = 0; k < 3; ++k) {
        q[k] = {glm::dot(p[k], tu), glm::dot(p[k], tv)};
        lo = glm::min(lo, q[k]);
        hi = glm::max(hi, q[k]);
      }
      metres.push_back(q);
    }
    // A chart wider than a page is baked at the density that fits.
    const float density = std::min(settings.texels_per_metre, limit / std::max({hi.x - lo.x, hi.y - lo.y, 1e-6f}));
    const glm::vec2 extent = (hi - lo) * density;
    c.size = glm::uvec2(glm::ceil(extent)) + glm::uvec2(2 * settings.padding + 1);
    for (const auto& q : metres) {
      std::array<glm::vec2, 3> uv;
      for (int k = 0; k < 3; ++k) uv[k] = (q[k] - lo) * density + glm::vec2(float(settings.padding) + 0.5f);
      c.uv.push_back(uv);
    }
  }
  return charts;
}

// 2D barycentrics of `p` in triangle `t` (weights of corners 1 and 2); false outside.
bool inside(const std::array<glm::vec2, 3>& t, glm::vec2 p, glm::vec2& uv) {
  const glm::vec2 e1 = t[1] - t[0], e2 = t[2] - t[0], d = p - t[0];
  const float det = e1.x * e2.y - e1.y * e2.x;
  if (std::abs(det) < 1e-12f) return false;
  uv = {(d.x * e2.y - d.y * e2.x) / det, (e1.x * d.y - e1.y * d.x) / det};
  constexpr float kEps = -1e-5f;
  return uv.x >= kEps && uv.y >= kEps && uv.x + uv.y <= 1.0f - kEps;
}

// What one texel stores: RGB light (local lights with shadow rays + indirect paths), A sun
// occlusion, at barycentrics `bary` of chart triangle `ct`.
struct TexelContext {
  const TraceScene& scene;
  const LightmapSettings& settings;
  const detail::DirectLights& direct;
  const detail::PathTracer& tracer;
  bool sun = false;
  glm::vec3 to_sun{0.0f, 1.0f, 0.0f};
};

glm::vec4 shade_texel(const TexelContext& ctx, const ChartTriangle& ct, glm::vec2 bary, uint64_t texel_id, uint64_t& chart_rays) {
  const TraceScene& scene = ctx.scene;
  const LightmapSettings& settings = ctx.settings;
  const bool sun = ctx.sun;
  const glm::vec3 to_sun = ctx.to_sun;
  TraceHit hit;
  hit.part = ct.part;
  hit.triangle = ct.triangle;
  hit.barycentric = bary;
  const auto p = scene.triangle_positions(ct.part, ct.triangle);
  const glm::vec3 ng = glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0]));
  HitPoint hp = scene.hit_point(hit, -ng);  // seen from the side it faces
  if (!hp.inputs.front_facing) hp = scene.hit_point(hit, ng);  // a mirroring part
  const Surface s = evaluate_surface(scene.asset(), *hp.material, hp.inputs);
  const glm::vec3 origin = TraceScene::offset_origin(hp.position, hp.geometric_normal);
  glm::vec3 light(0.0f);
  if (settings.direct_lights)
    ctx.direct.gather(scene, hp.position, origin, s.normal, 1.0f, chart_rays,
                    [&](const glm::vec3& l, const glm::vec3& e) { light += e * std::max(glm::dot(s.normal, l), 0.0f); });
  glm::vec3 indirect(0.0f);
  for (uint32_t i = 0; i < settings.samples; ++i) {
    uint32_t rng = sample_seed(texel_id ^ (uint64_t(settings.seed) << 40), i, 3);
    const glm::vec3 d = detail::cosine_direction(s.normal, next_uniform(rng), next_uniform(rng));
    indirect += ctx.tracer.radiance(origin, d, settings.bounces, rng, chart_rays);
  }
  if (settings.samples > 0) light += indirect / float(settings.samples);
  float visible = 1.0f;  // no sun (or no rays for it): nothing to occlude
  if (sun && settings.sun_samples > 0) {
    visible = 0.0f;
    for (uint32_t i = 0; i < settings.sun_samples; ++i) {
      uint32_t rng = sample_seed(texel_id ^ (uint64_t(settings.seed) << 40), i, 4);
      // Uniform over the disc's cone.
      const float cos_max = std::cos(settings.sun_disc);
      const float cos_t = 1.0f - next_uniform(rng) * (1.0f - cos_max);
      const float sin_t = std::sqrt(std::max(0.0f, 1.0f - cos_t * cos_t)), phi = 2.0f * detail::kPi * next_uniform(rng);
      const glm::vec3 a = glm::normalize(glm::cross(to_sun, std::abs(to_sun.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0)));
      const glm::vec3 b = glm::cross(to_sun, a);
      const glm::vec3 d = cos_t * to_sun + sin_t * (std::cos(phi) * a + std::sin(phi) * b);
      chart_rays += 1;
      const glm::vec3 through = scene.transmittance({origin, d});  // glass lets part of it through
      visible += (through.r + through.g + through.b) / 3.0f;
    }
    visible /= float(settings.sun_samples);
  }
  return {light, visible};
}

// Fills the chart's uncovered texels from covered neighbours, `rings` rings deep (filled texels
// are marked 2 and feed the next ring).
void fill_uncovered(const Chart& chart, uint32_t size, uint32_t rings, float* out, uint8_t* covered) {
  for (uint32_t pass = 0; pass < rings; ++pass) {
    std::vector<std::pair<std::size_t, glm::vec4>> fills;
    for (uint32_t y = chart.origin.y; y < chart.origin.y + chart.size.y; ++y)
      for (uint32_t x = chart.origin.x; x < chart.origin.x + chart.size.x; ++x) {
        const std::size_t i = std::size_t(y) * size + x;
        if (covered[i]) continue;
        glm::vec4 sum(0.0f);
        int n = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = int(x) + dx, ny = int(y) + dy;
            if (nx < int(chart.origin.x) || ny < int(chart.origin.y) || nx >= int(chart.origin.x + chart.size.x) ||
                ny >= int(chart.origin.y + chart.size.y))
              continue;
            const std::size_t j = std::size_t(ny) * size + std::size_t(nx);
            if (covered[j] == 0) continue;
            sum += glm::vec4(out[4 * j], out[4 * j + 1], out[4 * j + 2], out[4 * j + 3]);
            n += 1;
          }
        if (n > 0) fills.push_back({i, sum / float(n)});
      }
    for (const auto& [i, v] : fills) {
      out[4 * i] = v.r, out[4 * i + 1] = v.g, out[4 * i + 2] = v.b, out[4 * i + 3] = v.a;
      covered[i] = 2;  // filled, not covered
    }
  }
}

}  // namespace

uint64_t lightmap_work_items(const LightmapLayout& layout) {
  uint64_t n = 0;
  for (const Chart& c : layout.charts) n += (c.size.y + kBandRows - 1) / kBandRows;
  return n;
}

LightmapLayout layout_lightmap(const TraceScene& scene, const LightmapSettings& settings) {
  if (!(settings.texels_per_metre > 0.0f) || settings.page_size < 16 || settings.page_size > 8192 ||
      2 * settings.padding + 2 > settings.page_size)
    throw Error("lightmap: texels_per_metre must be > 0, page_size in 16..8192 and padding below half a page");
  std::vector<ChartBuild> charts;
  std::vector<std::string> warnings;
  std::vector<uint32_t> parts = settings.parts;
  if (parts.empty())
    for (uint32_t part = 0; part < scene.part_count(); ++part) parts.push_back(part);
  for (uint32_t part : parts) {
    if (part >= scene.part_count())
      throw Error("lightmap: part " + std::to_string(part) + " of " + std::to_string(scene.part_count()));
    std::vector<ChartBuild> c = part_charts(scene, part, settings, warnings);
    for (ChartBuild& b : c) charts.push_back(std::move(b));
  }
  std::vector<uint32_t> order(charts.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return charts[a].size.y > charts[b].size.y; });
  LightmapLayout layout;
  layout.warnings = std::move(warnings);
  layout.page_size = settings.page_size;
  layout.charts.resize(charts.size());
  uint32_t page = 0, x = 0, y = 0, shelf = 0;
  bool any = false;
  for (uint32_t i : order) {
    const glm::uvec2 size = glm::min(charts[i].size, glm::uvec2(settings.page_size));
    if (x + size.x > settings.page_size) {  // next shelf
      x = 0;
      y += shelf;
      shelf = 0;
    }
    if (y + size.y > settings.page_size) {  // next page
      page += 1;
      x = y = shelf = 0;
    }
    layout.charts[i].page = page;
    layout.charts[i].origin = {x, y};
    layout.charts[i].size = size;
    x += size.x;
    shelf = std::max(shelf, size.y);
    any = true;
  }
  layout.pages = any ? page + 1 : 0;
  for (uint32_t i = 0; i < charts.size(); ++i) {
    Chart& c = layout.charts[i];
    c.first_triangle = static_cast<uint32_t>(layout.triangles.size());
    c.triangle_count = static_cast<uint32_t>(charts[i].triangles.size());
    for (std::size_t t = 0; t < charts[i].triangles.size(); ++t) {
      ChartTriangle ct;
      ct.part = charts[i].part;
      ct.triangle = charts[i].triangles[t];
      for (int k = 0; k < 3; ++k) ct.uv[k] = charts[i].uv[t][k] + glm::vec2(c.origin);
      layout.triangles.push_back(ct);
    }
  }
  return layout;
}

glm::vec4 Lightmap::texel(uint32_t page, uint32_t x, uint32_t y) const {
  const auto* f = reinterpret_cast<const float*>(pages.at(page).pixels.data());
  const std::size_t i = (std::size_t(y) * layout.page_size + x) * 4;
  return {f[i], f[i + 1], f[i + 2], f[i + 3]};
}

Lightmap bake_lightmap(jobs::JobScheduler& jobs, const TraceScene& scene, const StaticLights& statics,
                       const LightmapSettings& settings, const RunControl& control) {
  if (settings.samples > (1u << 20) || settings.sun_samples > 4096 || settings.bounces > 64)
    throw Error("lightmap: samples at most 1048576, sun_samples at most 4096, bounces at most 64");
  const auto start = std::chrono::steady_clock::now();
  Lightmap map;
  map.layout = layout_lightmap(scene, settings);
  const uint32_t size = map.layout.page_size;
  const std::size_t texels = std::size_t(size) * size;
  map.pages.resize(map.layout.pages);
  for (render::HostImage& img : map.pages) {
    img.width = img.height = size;
    img.type = render::PixelType::f32;
    img.pixels.assign(texels * 4 * sizeof(float), std::byte{0});
  }
  map.covered.assign(texels * map.layout.pages, 0);
  // The lights the texels see directly: every local light, shadowed; the sun's direct light is
  // the real-time pass's (it reads the occlusion below), so it is not in the RGB.
  StaticLights local = statics;
  local.suns.clear();
  const detail::DirectLights direct(local.lights, local.suns, [](const auto&) { return true; });
  const detail::PathTracer tracer(scene, statics);
  const bool sun = !statics.suns.empty() && detail::finite(statics.suns[0].direction) &&
                   glm::length(statics.suns[0].direction) > 0.0f;
  const glm::vec3 to_sun = sun ? -glm::normalize(statics.suns[0].direction) : glm::vec3(0, 1, 0);
  const TexelContext ctx{scene, settings, direct, tracer, sun, to_sun};
  // Work items: bands of kBandRows rows of a chart (a floor's chart alone can be half the
  // texels: one item per chart left one worker with it), then each chart's uncovered texels
  // filled once all its bands are done.
  struct Band {
    uint32_t chart, y0, y1;
  };
  std::vector<Band> bands;
  for (uint32_t c = 0; c < map.layout.charts.size(); ++c) {
    const Chart& chart = map.layout.charts[c];
    for (uint32_t y = chart.origin.y; y < chart.origin.y + chart.size.y; y += kBandRows)
      bands.push_back({c, y, std::min(y + kBandRows, chart.origin.y + chart.size.y)});
  }
  std::atomic<uint64_t> rays{0};
  map.complete = run_items(
      jobs, bands.size(),
      [&](uint64_t b) {
        const Chart& chart = map.layout.charts[bands[b].chart];
        auto* out = reinterpret_cast<float*>(map.pages[chart.page].pixels.data());
        uint8_t* covered = map.covered.data() + std::size_t(chart.page) * texels;
        uint64_t chart_rays = 0;
        for (uint32_t y = bands[b].y0; y < bands[b].y1; ++y)
          for (uint32_t x = chart.origin.x; x < chart.origin.x + chart.size.x; ++x) {
            const glm::vec2 centre(float(x) + 0.5f, float(y) + 0.5f);
            for (uint32_t t = chart.first_triangle; t < chart.first_triangle + chart.triangle_count; ++t) {
              const ChartTriangle& ct = map.layout.triangles[t];
              glm::vec2 bary;
              if (!inside(ct.uv, centre, bary)) continue;
              const glm::vec4 v = shade_texel(ctx, ct, bary, std::size_t(chart.page) * texels + std::size_t(y) * size + x, chart_rays);
              float* o = out + (std::size_t(y) * size + x) * 4;
              o[0] = v.r, o[1] = v.g, o[2] = v.b, o[3] = v.a;
              covered[std::size_t(y) * size + x] = 1;
              break;
            }
          }
        rays.fetch_add(chart_rays, std::memory_order_relaxed);
      },
      control);
  if (map.complete)
    map.complete = run_items(jobs, map.layout.charts.size(), [&](uint64_t c) {
      const Chart& chart = map.layout.charts[c];
      fill_uncovered(chart, size, settings.padding + 1, reinterpret_cast<float*>(map.pages[chart.page].pixels.data()),
                     map.covered.data() + std::size_t(chart.page) * texels);
    });
  for (uint8_t& c : map.covered) c = c == 1 ? 1 : 0;
  map.rays = rays.load();
  map.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return map;
}

}  // namespace halogen::bake
