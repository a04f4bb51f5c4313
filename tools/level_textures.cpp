// See level_textures.h. Each pattern is a function of the texel centre (u, v) in [0, 1) of the
// tile, giving linear albedo, height (texels), roughness and metalness; the normal map comes
// from the height with wrapped central differences, the occlusion from how far a texel sits
// below its neighbourhood's mean height (also wrapped). Features are cells of a whole-number
// grid over the tile and the noise is tiling_fbm's, so every image tiles.
#include "level_textures.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "halogen/render/error.h"
#include "halogen/render/srgb.h"
#include "procedural_noise.h"

namespace halogen::tools {
namespace {

using json = nlohmann::json;

struct Rgb {
  float r, g, b;
};
Rgb mix(Rgb a, Rgb b, float t) { return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t}; }
Rgb scale(Rgb c, float s) { return {c.r * s, c.g * s, c.b * s}; }
Rgb rgb(const std::array<float, 3>& c) { return {c[0], c[1], c[2]}; }

struct Surface {
  Rgb albedo;
  float height;  // texels
  float roughness;
  float metallic;
};

// Distance in texels from (u, v) to the nearest edge of its cell in a grid of `cols` x `rows`
// cells over the tile, each odd row shifted by `shift` cells (running bond); also the cell's index.
struct Cell {
  float edge;  // texels to the nearest cell edge
  uint32_t col, row;
};
Cell grid_cell(float u, float v, uint32_t cols, uint32_t rows, float shift, float size) {
  const float y = v * float(rows), row = std::floor(y);
  const uint32_t r = uint32_t(int32_t(row) % int32_t(rows) + int32_t(rows)) % rows;
  const float x = u * float(cols) + (r % 2 ? shift : 0.0f), col = std::floor(x);
  const float du = std::min(x - col, col + 1.0f - x) * size / float(cols);
  const float dv = std::min(y - row, row + 1.0f - y) * size / float(rows);
  return {std::min(du, dv), uint32_t(int32_t(col) % int32_t(cols) + int32_t(cols)) % cols, r};
}

// Cast concrete: large blotches, fine grain, pores, and the faint ridges of formwork boards.
Surface concrete(const LevelMaterialParams& p, float u, float v, float size) {
  const float blotch = tiling_fbm(u, v, 3, 3, p.seed, 5);
  const float grain = tiling_fbm(u, v, 32, 32, p.seed + 1, 2);
  // Pores: one candidate per cell of a 48 x 48 grid, present with probability `pores`.
  constexpr uint32_t kPoreCells = 48;
  float pore = 0.0f;
  const int cx = int(u * kPoreCells), cy = int(v * kPoreCells);
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const uint32_t gx = uint32_t((cx + dx + int(kPoreCells)) % int(kPoreCells));
      const uint32_t gy = uint32_t((cy + dy + int(kPoreCells)) % int(kPoreCells));
      if (rand01(gx, gy, p.seed + 2) >= p.pores) continue;
      const float px = (float(cx + dx) + rand01(gx, gy, p.seed + 3)) / kPoreCells;
      const float py = (float(cy + dy) + rand01(gx, gy, p.seed + 4)) / kPoreCells;
      const float radius = 0.6f + 1.6f * rand01(gx, gy, p.seed + 5);  // texels
      const float d = std::hypot(u - px, v - py) * size;
      pore = std::max(pore, bump(d / radius));
    }
  // The boards' joints run along u only: a ridge where one board meets the next.
  const float board_v = v * float(p.rows), board_edge = std::abs(board_v - std::round(board_v)) * size / float(p.rows);
  const float ridge = bump(board_edge / 1.5f);
  const float shade = 1.0f + p.variation * (2.0f * blotch - 1.0f) + 0.12f * (grain - 0.5f) - 0.35f * pore - 0.08f * ridge;
  return {scale(rgb(p.colour), shade), p.relief * (grain - 0.5f) - 2.0f * p.relief * pore + 0.6f * p.relief * ridge,
          p.roughness[0] + (p.roughness[1] - p.roughness[0]) * grain, p.metallic};
}

// Painted concrete blocks in running bond: recessed mortar joints, paint chipped (more at the
// blocks' edges) down to the concrete under it.
Surface blocks(const LevelMaterialParams& p, float u, float v, float size) {
  const Cell c = grid_cell(u, v, p.columns, p.rows, 0.5f, size);
  const float mortar_half = 1.5f;  // texels
  const float joint = 1.0f - smoothstep(mortar_half - 0.5f, mortar_half + 1.5f, c.edge);
  const float grain = tiling_fbm(u, v, 24, 24, p.seed + 1, 3);
  const float chips = tiling_fbm(u, v, 6, 6, p.seed + 2, 4) + 0.25f * bump(c.edge / 6.0f);
  const float chipped = smoothstep(1.0f - p.wear, 1.02f - p.wear, chips);
  const float block_tone = 0.94f + 0.12f * rand01(c.col, c.row, p.seed + 3);
  const float grime = tiling_fbm(u, v, 2, 4, p.seed + 4, 4);
  Rgb paint = scale(rgb(p.colour), block_tone * (1.0f + p.variation * (2.0f * grime - 1.0f)));
  const Rgb under = scale(rgb(p.under), 0.85f + 0.3f * grain);
  Rgb albedo = mix(paint, under, chipped);
  albedo = mix(albedo, scale(rgb(p.under), 0.7f), joint);
  const float height = p.relief * (0.25f * (grain - 0.5f) - 0.6f * chipped - 2.0f * joint);
  const float roughness = p.roughness[0] + (p.roughness[1] - p.roughness[0]) * std::max(chipped, joint);
  return {albedo, height, roughness, p.metallic};
}

// Steel floor and wall plate: square panels with seams, rivets along the panel edges, brushed
// streaks, worn patches that are shinier.
Surface plate(const LevelMaterialParams& p, float u, float v, float size) {
  const uint32_t n = std::max(p.columns, 1u);
  const Cell c = grid_cell(u, v, n, n, 0.0f, size);
  const float seam = 1.0f - smoothstep(0.5f, 2.0f, c.edge);
  // Rivets: 6 per panel edge, 5 texels in from it.
  const float panel = size / float(n), inset = 5.0f;
  const float lx = std::fmod(u * size, panel), ly = std::fmod(v * size, panel);
  float rivet = 0.0f;
  constexpr int kRivets = 6;
  for (int i = 0; i < kRivets; ++i) {
    const float along = (float(i) + 0.5f) / kRivets * panel;
    for (const auto& [rx, ry] : {std::pair{along, inset}, std::pair{along, panel - inset}, std::pair{inset, along},
                                 std::pair{panel - inset, along}})
      rivet = std::max(rivet, bump(std::hypot(lx - rx, ly - ry) / 2.2f));
  }
  const float brushed = tiling_fbm(u, v, 1, 96, p.seed + 1, 2);
  const float wear = smoothstep(1.0f - p.wear, 1.1f - p.wear, tiling_fbm(u, v, 4, 4, p.seed + 2, 4));
  const float tone = 1.0f + p.variation * (2.0f * tiling_fbm(u, v, 3, 3, p.seed + 3, 3) - 1.0f) + 0.1f * (brushed - 0.5f);
  Rgb albedo = scale(rgb(p.colour), tone * (1.0f + 0.15f * wear));
  albedo = mix(albedo, scale(rgb(p.under), 1.0f), seam);  // dirt in the seams
  const float height = p.relief * (1.2f * rivet - 1.5f * seam + 0.1f * (brushed - 0.5f));
  const float roughness = std::clamp(p.roughness[1] - (p.roughness[1] - p.roughness[0]) * (0.5f * brushed + wear), 0.0f, 1.0f);
  return {albedo, height, roughness, p.metallic * (1.0f - seam)};
}

// Wooden planks along u: grain stretched along them, a tone per plank, grooves between planks,
// one butt joint per plank at a random place, nail heads either side of it.
Surface planks(const LevelMaterialParams& p, float u, float v, float size) {
  const uint32_t rows = std::max(p.rows, 1u);
  const float plank = std::floor(v * float(rows));
  const uint32_t row = uint32_t(int32_t(plank) % int32_t(rows) + int32_t(rows)) % rows;
  const float joint_u = rand01(row, 0, p.seed + 3);
  float du = u - joint_u;
  du -= std::round(du);  // wrapped distance to the joint, in tiles
  const float y = v * float(rows) - plank;
  const float edge = std::min({std::min(y, 1.0f - y) * size / float(rows), std::abs(du) * size});
  const float groove = 1.0f - smoothstep(0.5f, 1.8f, edge);
  const float grain = tiling_fbm(u + 0.37f * float(row), v, 2, 8 * rows, p.seed + 1, 3);  // wraps: row is periodic
  const float rings = 0.5f + 0.5f * std::sin(40.0f * grain);
  const float tone = 0.85f + 0.3f * rand01(row, 1, p.seed + 4);
  float nail = 0.0f;
  for (float side : {-1.0f, 1.0f})
    for (float at : {0.3f, 0.7f})
      nail = std::max(nail, bump(std::hypot((du * size) - side * 5.0f, (y - at) * size / float(rows)) / 1.6f));
  Rgb albedo = scale(rgb(p.colour), tone * (1.0f + p.variation * (rings - 0.5f)));
  albedo = mix(albedo, scale(rgb(p.colour), 0.35f), groove);
  albedo = mix(albedo, Rgb{0.12f, 0.12f, 0.13f}, nail);
  const float height = p.relief * (0.4f * (rings - 0.5f) - 2.0f * groove + 0.5f * nail);
  const float roughness = p.roughness[0] + (p.roughness[1] - p.roughness[0]) * rings;
  return {albedo, height, roughness, nail > 0.5f ? 0.8f : p.metallic};
}

}  // namespace

LevelTexel sample_level_material(const LevelMaterialParams& p, float u, float v, uint32_t texels) {
  const Surface s = [&] {
    const float size = float(texels);
    switch (p.pattern) {
      case TexturePattern::concrete: return concrete(p, u, v, size);
      case TexturePattern::blocks: return blocks(p, u, v, size);
      case TexturePattern::plate: return plate(p, u, v, size);
      case TexturePattern::planks: return planks(p, u, v, size);
    }
    return concrete(p, u, v, size);
  }();
  return {{s.albedo.r, s.albedo.g, s.albedo.b}, s.height, s.roughness, s.metallic};
}

namespace {

// Occlusion: a texel below the mean height of the (wrapped) 9 x 9 texels round it is in a
// cavity; 1 - 0.12 per texel of depth, never below 0.4.
std::vector<float> occlusion(const std::vector<float>& h, uint32_t n) {
  constexpr int kR = 4;
  const int s = int(n);
  std::vector<float> rows(h.size()), ao(h.size());
  for (int y = 0; y < s; ++y)  // box filter: rows, then columns
    for (int x = 0; x < s; ++x) {
      float sum = 0.0f;
      for (int k = -kR; k <= kR; ++k) sum += h[std::size_t(y) * n + std::size_t((x + k + s) % s)];
      rows[std::size_t(y) * n + std::size_t(x)] = sum / float(2 * kR + 1);
    }
  for (int y = 0; y < s; ++y)
    for (int x = 0; x < s; ++x) {
      float sum = 0.0f;
      for (int k = -kR; k <= kR; ++k) sum += rows[std::size_t((y + k + s) % s) * n + std::size_t(x)];
      const float depth = sum / float(2 * kR + 1) - h[std::size_t(y) * n + std::size_t(x)];
      ao[std::size_t(y) * n + std::size_t(x)] = std::max(0.4f, 1.0f - 0.12f * std::max(depth, 0.0f));
    }
  return ao;
}

// --- the parameter file --------------------------------------------------------------------

[[noreturn]] void fail(const std::string& path, const std::string& field, const std::string& problem) {
  throw render::Error("level textures '" + path + "': " + field + ": " + problem);
}

float number(const json& j, const std::string& path, const std::string& field, float fallback, float lo, float hi) {
  if (j.is_null()) return fallback;
  if (!j.is_number()) fail(path, field, "expected a number");
  const double v = j.get<double>();
  if (!std::isfinite(v) || v < lo || v > hi)
    fail(path, field, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " + j.dump() + ")");
  return float(v);
}

uint32_t count(const json& j, const std::string& path, const std::string& field, uint32_t fallback, uint32_t lo, uint32_t hi) {
  if (j.is_null()) return fallback;
  if (!j.is_number_integer() || j.get<int64_t>() < lo || j.get<int64_t>() > hi)
    fail(path, field, "expected a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " + j.dump() + ")");
  return uint32_t(j.get<int64_t>());
}

template <std::size_t N>
std::array<float, N> numbers(const json& j, const std::string& path, const std::string& field, std::array<float, N> fallback) {
  if (j.is_null()) return fallback;
  if (!j.is_array() || j.size() != N) fail(path, field, "expected " + std::to_string(N) + " numbers");
  for (std::size_t i = 0; i < N; ++i) fallback[i] = number(j[i], path, field + "[" + std::to_string(i) + "]", 0, 0, 1);
  return fallback;
}

json member(const json& j, const char* key) { return j.contains(key) ? j.at(key) : json(); }

LevelMaterialParams read_material(const std::string& path, const std::string& name, const json& j) {
  const std::string at = "materials." + name;
  if (!j.is_object()) fail(path, at, "expected an object");
  static const std::map<std::string, TexturePattern> kPatterns = {
      {"concrete", TexturePattern::concrete}, {"blocks", TexturePattern::blocks},
      {"plate", TexturePattern::plate}, {"planks", TexturePattern::planks}};
  static const char* kKeys[] = {"pattern", "seed", "colour", "under", "variation", "relief", "roughness",
                                "metallic", "rows", "columns", "wear", "pores", "_comment"};
  for (const auto& [key, value] : j.items())
    if (std::find_if(std::begin(kKeys), std::end(kKeys), [&](const char* k) { return key == k; }) == std::end(kKeys))
      fail(path, at + "." + key, "unknown key");
  LevelMaterialParams p;
  p.name = name;
  const json pattern = member(j, "pattern");
  if (!pattern.is_string() || !kPatterns.contains(pattern.get<std::string>()))
    fail(path, at + ".pattern", "expected \"concrete\", \"blocks\", \"plate\" or \"planks\"");
  p.pattern = kPatterns.at(pattern.get<std::string>());
  p.seed = count(member(j, "seed"), path, at + ".seed", p.seed, 0, 0x7fffffff);
  p.colour = numbers<3>(member(j, "colour"), path, at + ".colour", p.colour);
  p.under = numbers<3>(member(j, "under"), path, at + ".under", p.under);
  p.variation = number(member(j, "variation"), path, at + ".variation", p.variation, 0, 1);
  p.relief = number(member(j, "relief"), path, at + ".relief", p.relief, 0, 16);
  p.roughness = numbers<2>(member(j, "roughness"), path, at + ".roughness", p.roughness);
  p.metallic = number(member(j, "metallic"), path, at + ".metallic", p.metallic, 0, 1);
  p.rows = count(member(j, "rows"), path, at + ".rows", p.rows, 1, 64);
  p.columns = count(member(j, "columns"), path, at + ".columns", p.columns, 1, 64);
  p.wear = number(member(j, "wear"), path, at + ".wear", p.wear, 0, 1);
  p.pores = number(member(j, "pores"), path, at + ".pores", p.pores, 0, 1);
  if (p.pattern == TexturePattern::blocks && p.rows % 2 != 0)
    fail(path, at + ".rows", "blocks in running bond need an even number of courses to tile (got " + std::to_string(p.rows) + ")");
  return p;
}

}  // namespace

LevelTextureParams read_level_texture_params(const std::string& path) {
  std::ifstream f(path);
  if (!f) fail(path, "file", "cannot be opened");
  json doc;
  try {
    doc = json::parse(f);
  } catch (const json::exception& e) {
    fail(path, "file", std::string("not valid JSON (") + e.what() + ")");
  }
  if (!doc.is_object()) fail(path, "file", "expected an object");
  LevelTextureParams params;
  params.size = count(member(doc, "size"), path, "size", params.size, 16, 2048);
  if ((params.size & (params.size - 1)) != 0) fail(path, "size", "must be a power of two (mipmaps of a tiling texture)");
  const json materials = member(doc, "materials");
  if (!materials.is_object() || materials.empty()) fail(path, "materials", "expected an object naming at least one material");
  for (const auto& [name, value] : materials.items()) {
    if (name.empty() || name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
      fail(path, "materials." + name, "a material's name is its file stem: lower-case letters, digits and _");
    params.materials.push_back(read_material(path, name, value));
  }
  return params;
}

std::vector<LevelTexture> make_level_textures(const LevelTextureParams& params) {
  std::vector<LevelTexture> out;
  const uint32_t n = params.size;
  const float size = float(n);
  for (const LevelMaterialParams& m : params.materials) {
    std::vector<LevelTexel> s(std::size_t(n) * n);
    std::vector<float> height(s.size());
    for (uint32_t y = 0; y < n; ++y)
      for (uint32_t x = 0; x < n; ++x) {
        const std::size_t i = std::size_t(y) * n + x;
        s[i] = sample_level_material(m, (float(x) + 0.5f) / size, (float(y) + 0.5f) / size, n);
        height[i] = s[i].height;
      }
    const std::vector<float> ao = occlusion(height, n);
    render::HostImage albedo = blank_rgba8(n, n), orm = blank_rgba8(n, n);
    for (std::size_t i = 0; i < s.size(); ++i) {
      std::byte* a = albedo.pixels.data() + 4 * i;
      for (int c = 0; c < 3; ++c) a[c] = std::byte{render::linear_to_srgb8(s[i].albedo[std::size_t(c)])};
      a[3] = std::byte{255};
      std::byte* o = orm.pixels.data() + 4 * i;
      o[0] = std::byte{to_byte(ao[i])};
      o[1] = std::byte{to_byte(s[i].roughness)};
      o[2] = std::byte{to_byte(s[i].metallic)};
      o[3] = std::byte{255};
    }
    out.push_back({m.name + "_albedo.png", std::move(albedo)});
    out.push_back({m.name + "_normal.png", normal_map_from_height(height, n, n, true)});
    out.push_back({m.name + "_orm.png", std::move(orm)});
  }
  return out;
}

}  // namespace halogen::tools
