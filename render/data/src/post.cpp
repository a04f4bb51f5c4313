// See post.h. The colour-correction LUT baker (run by extraction's job every frame, and by tests
// and benches directly), its CPU reader, and the post settings' names and validation. The
// curves themselves are shared with the shaders (shared/post_encoding.h).
#include "halogen/render/post.h"

#include <algorithm>
#include <cmath>

#include "halogen/render/error.h"
#include "halogen/render/shared/post_encoding.h"

namespace halogen::render {
namespace {

uint32_t pack_rgba8(glm::vec3 c) {
  auto q = [](float v) { return static_cast<uint32_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  return q(c.x) | (q(c.y) << 8) | (q(c.z) << 16) | (255u << 24);
}

glm::vec3 unpack_rgba8(uint32_t t) {
  return glm::vec3(float(t & 0xFFu), float((t >> 8) & 0xFFu), float((t >> 16) & 0xFFu)) / 255.0f;
}

void check(bool ok, const std::string& where, const std::string& field, const std::string& what) {
  if (!ok) throw Error(where + ": " + field + ": " + what);
}

bool finite3(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void validate_grade(const ColorGrade& g, const std::string& where, const std::string& name) {
  auto in = [](glm::vec3 v, float lo, float hi) {
    return finite3(v) && v.x >= lo && v.y >= lo && v.z >= lo && v.x <= hi && v.y <= hi && v.z <= hi;
  };
  check(in(g.shadows, -1.0f, 1.0f), where, name + ".shadows", "expected finite values in [-1, 1]");
  check(in(g.midtones, 0.1f, 10.0f), where, name + ".midtones", "expected finite values in [0.1, 10]");
  check(in(g.highlights, 0.0f, 4.0f), where, name + ".highlights", "expected finite values in [0, 4]");
  check(std::isfinite(g.contrast) && g.contrast >= 0.0f && g.contrast <= 4.0f, where, name + ".contrast",
        "expected a finite number in [0, 4]");
  check(std::isfinite(g.brightness) && g.brightness >= -1.0f && g.brightness <= 1.0f, where, name + ".brightness",
        "expected a finite number in [-1, 1]");
}

}  // namespace

const char* tone_curve_name(ToneCurve curve) {
  switch (curve) {
    case ToneCurve::clamp: return "clamp";
    case ToneCurve::reinhard: return "reinhard";
    case ToneCurve::aces: return "aces";
  }
  return "unknown";
}

ToneCurve parse_tone_curve(const std::string& name, const std::string& where) {
  for (ToneCurve c : {ToneCurve::clamp, ToneCurve::reinhard, ToneCurve::aces})
    if (name == tone_curve_name(c)) return c;
  throw Error(where + ": unknown tone curve '" + name + "' (expected clamp, reinhard or aces)");
}

bool is_identity(const ColorGrade& g) {
  return g.shadows == glm::vec3(0.0f) && g.midtones == glm::vec3(1.0f) && g.highlights == glm::vec3(1.0f) &&
         g.contrast == 1.0f && g.brightness == 0.0f;
}

bool post_active(const PostProcess& p) {
  return p.exposure != 1.0f || p.tone != ToneCurve::clamp || p.bloom.enabled || p.color.enabled || p.grain.enabled ||
         p.motion_blur.enabled || p.dof.enabled || p.lens.enabled;
}

void validate_post(const PostProcess& p, const std::string& where) {
  check(std::isfinite(p.exposure) && p.exposure >= 0.0f && p.exposure <= 1e4f, where, "post.exposure",
        "expected a finite number in [0, 10000]");
  check(p.tone == ToneCurve::clamp || p.tone == ToneCurve::reinhard || p.tone == ToneCurve::aces, where, "post.tone",
        "unknown tone curve " + std::to_string(int(p.tone)));
  check(std::isfinite(p.white) && p.white >= 0.01f && p.white <= 1e4f, where, "post.white",
        "expected a finite number in [0.01, 10000]");
  const Bloom& b = p.bloom;
  check(std::isfinite(b.threshold) && b.threshold >= 0.0f && b.threshold <= 1e4f, where, "post.bloom.threshold",
        "expected a finite number in [0, 10000]");
  check(std::isfinite(b.knee) && b.knee >= 0.0f && b.knee <= 1e4f, where, "post.bloom.knee",
        "expected a finite number in [0, 10000]");
  check(std::isfinite(b.intensity) && b.intensity >= 0.0f && b.intensity <= 100.0f, where, "post.bloom.intensity",
        "expected a finite number in [0, 100]");
  check(b.levels >= 1 && b.levels <= kMaxBloomLevels, where, "post.bloom.levels",
        "expected 1.." + std::to_string(kMaxBloomLevels) + ", got " + std::to_string(b.levels));
  const ColorCorrection& c = p.color;
  validate_grade(c.near_grade, where, "post.color.near");
  validate_grade(c.far_grade, where, "post.color.far");
  check(std::isfinite(c.near_depth) && std::isfinite(c.far_depth) && c.near_depth >= 0.0f && c.far_depth > c.near_depth,
        where, "post.color", "expected 0 <= near_depth < far_depth, got " + std::to_string(c.near_depth) + " and " +
                                 std::to_string(c.far_depth));
  check(c.lut_size >= kMinLutSize && c.lut_size <= kMaxLutSize, where, "post.color.lut_size",
        "expected " + std::to_string(kMinLutSize) + ".." + std::to_string(kMaxLutSize) + ", got " +
            std::to_string(c.lut_size));
  check(std::isfinite(p.grain.intensity) && p.grain.intensity >= 0.0f && p.grain.intensity <= 0.5f, where,
        "post.grain.intensity", "expected a finite number in [0, 0.5]");
  check(std::isfinite(p.motion_blur.shutter) && p.motion_blur.shutter >= 0.0f && p.motion_blur.shutter <= 4.0f, where,
        "post.motion_blur.shutter", "expected a finite number in [0, 4]");
  check(std::isfinite(p.motion_blur.threshold_px) && p.motion_blur.threshold_px >= 0.0f, where,
        "post.motion_blur.threshold_px", "expected a finite number >= 0");
  const DepthOfField& d = p.dof;
  check(std::isfinite(d.focus_distance) && d.focus_distance >= 0.0f && d.focus_distance <= 1e6f, where,
        "post.dof.focus_distance", "expected a finite number in [0, 1e6]");
  check(std::isfinite(d.focus_range) && d.focus_range >= 0.0f && d.focus_range <= 1e6f, where, "post.dof.focus_range",
        "expected a finite number in [0, 1e6]");
  check(std::isfinite(d.transition) && d.transition >= 0.01f && d.transition <= 1e6f, where, "post.dof.transition",
        "expected a finite number in [0.01, 1e6]");
  check(std::isfinite(d.max_radius_px) && d.max_radius_px >= 1.0f && d.max_radius_px <= 32.0f, where,
        "post.dof.max_radius_px", "expected a finite number in [1, 32]");
  const LensReflections& l = p.lens;
  check(std::isfinite(l.intensity) && l.intensity >= 0.0f && l.intensity <= 10.0f, where, "post.lens.intensity",
        "expected a finite number in [0, 10]");
  check(l.ghosts >= 1 && l.ghosts <= 8, where, "post.lens.ghosts", "expected 1..8, got " + std::to_string(l.ghosts));
  check(std::isfinite(l.ghost_spacing) && l.ghost_spacing >= 0.0f && l.ghost_spacing <= 1.0f, where,
        "post.lens.ghost_spacing", "expected a finite number in [0, 1]");
  check(std::isfinite(l.halo_radius) && l.halo_radius >= 0.0f && l.halo_radius <= 1.0f, where, "post.lens.halo_radius",
        "expected a finite number in [0, 1]");
  check(std::isfinite(l.halo_intensity) && l.halo_intensity >= 0.0f && l.halo_intensity <= 10.0f, where,
        "post.lens.halo_intensity", "expected a finite number in [0, 10]");
}

glm::vec3 apply_color_grade(const ColorGrade& g, glm::vec3 e) {
  return {encoding::grade_channel(e.x, g.shadows.x, g.midtones.x, g.highlights.x, g.contrast, g.brightness),
          encoding::grade_channel(e.y, g.shadows.y, g.midtones.y, g.highlights.y, g.contrast, g.brightness),
          encoding::grade_channel(e.z, g.shadows.z, g.midtones.z, g.highlights.z, g.contrast, g.brightness)};
}

void bake_color_lut(const ColorGrade& g, uint32_t size, uint32_t first_slice, uint32_t last_slice, uint32_t* lut) {
  const float step = 1.0f / float(size - 1);  // texel i holds the input i / (size - 1)
  for (uint32_t b = first_slice; b < last_slice; ++b)
    for (uint32_t gr = 0; gr < size; ++gr)
      for (uint32_t r = 0; r < size; ++r)
        lut[(std::size_t(b) * size + gr) * size + r] =
            pack_rgba8(apply_color_grade(g, glm::vec3(float(r) * step, float(gr) * step, float(b) * step)));
}

void bake_color_luts(ColorCorrection& c) {
  const std::size_t texels = std::size_t(c.lut_size) * c.lut_size * c.lut_size;
  c.near_lut.resize(texels);
  c.far_lut.resize(texels);
  bake_color_lut(c.near_grade, c.lut_size, 0, c.lut_size, c.near_lut.data());
  bake_color_lut(c.far_grade, c.lut_size, 0, c.lut_size, c.far_lut.data());
}

glm::vec3 sample_color_lut(const std::vector<uint32_t>& lut, uint32_t size, glm::vec3 encoded) {
  const glm::vec3 x = glm::clamp(encoded, 0.0f, 1.0f) * float(size - 1);
  const glm::uvec3 i0 = glm::min(glm::uvec3(x), glm::uvec3(size - 2));
  const glm::vec3 f = x - glm::vec3(i0);
  auto at = [&](uint32_t r, uint32_t g, uint32_t b) { return unpack_rgba8(lut[(std::size_t(b) * size + g) * size + r]); };
  glm::vec3 c(0.0f);
  for (uint32_t k = 0; k < 8; ++k) {
    const glm::uvec3 o((k & 1) ? 1 : 0, (k & 2) ? 1 : 0, (k & 4) ? 1 : 0);
    const glm::vec3 w = glm::mix(glm::vec3(1.0f) - f, f, glm::vec3(o));
    c += w.x * w.y * w.z * at(i0.x + o.x, i0.y + o.y, i0.z + o.z);
  }
  return c;
}

}  // namespace halogen::render
