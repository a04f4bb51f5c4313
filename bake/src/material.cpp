// See material.h. Mirrors render/shaders/material.glsl line by line; keep the two in step.
#include "halogen/bake/material.h"

#include <cmath>
#include <cstddef>

#include "halogen/render/shared/gbuffer_encoding.h"

namespace halogen::bake {
namespace {

float srgb_to_linear(float c) { return c > 0.04045f ? std::pow((c + 0.055f) / 1.055f, 2.4f) : c / 12.92f; }

glm::vec4 texel(const render::HostImage& image, bool srgb, int x, int y) {
  const auto w = int(image.width), h = int(image.height);
  x %= w;
  y %= h;
  if (x < 0) x += w;
  if (y < 0) y += h;
  const std::byte* p = image.pixels.data() + (std::size_t(y) * std::size_t(w) + std::size_t(x)) * 4;
  glm::vec4 c{float(std::to_integer<int>(p[0])), float(std::to_integer<int>(p[1])), float(std::to_integer<int>(p[2])),
              float(std::to_integer<int>(p[3]))};
  c /= 255.0f;
  if (srgb) c = glm::vec4(srgb_to_linear(c.r), srgb_to_linear(c.g), srgb_to_linear(c.b), c.a);
  return c;
}

}  // namespace

glm::vec4 sample_texture(const render::SceneAsset& asset, int32_t texture, glm::vec2 uv, glm::vec4 fallback) {
  if (texture < 0 || std::size_t(texture) >= asset.textures.size()) return fallback;
  const render::TextureAsset& t = asset.textures[std::size_t(texture)];
  const render::HostImage& image = t.image;
  if (image.empty() || image.type != render::PixelType::u8 || image.channels != 4 ||
      image.pixels.size() < std::size_t(image.width) * image.height * 4)
    return fallback;
  if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) return texel(image, t.srgb, 0, 0);
  // Vulkan's linear filter: texel centres at half-integers.
  const float fx = (uv.x - std::floor(uv.x)) * float(image.width) - 0.5f;
  const float fy = (uv.y - std::floor(uv.y)) * float(image.height) - 0.5f;
  const float x0 = std::floor(fx), y0 = std::floor(fy);
  const float ax = fx - x0, ay = fy - y0;
  const int ix = int(x0), iy = int(y0);
  const glm::vec4 top = glm::mix(texel(image, t.srgb, ix, iy), texel(image, t.srgb, ix + 1, iy), ax);
  const glm::vec4 bottom = glm::mix(texel(image, t.srgb, ix, iy + 1), texel(image, t.srgb, ix + 1, iy + 1), ax);
  return glm::mix(top, bottom, ay);
}

Surface evaluate_surface(const render::SceneAsset& asset, const render::MaterialAsset& m, const SurfaceInputs& in) {
  using namespace encoding;
  const glm::vec4 white(1.0f), flat(0.5f, 0.5f, 1.0f, 1.0f);
  const glm::vec4 base = m.base_color * sample_texture(asset, m.base_color_texture, in.uv, white);
  const glm::vec4 mr_texel = sample_texture(asset, m.metallic_roughness_texture, in.uv, white);
  const glm::vec2 mr(mr_texel.g, mr_texel.b);  // roughness in G, metallic in B
  const float metallic = m.metallic * mr.y;
  const float roughness = m.roughness * mr.x;
  Surface s;
  s.occlusion = glm::mix(1.0f, sample_texture(asset, m.occlusion_texture, in.uv, white).r, m.occlusion_strength);
  s.emissive = m.emissive * glm::vec3(sample_texture(asset, m.emissive_texture, in.uv, white));

  // Collapsed normals face the eye; a collapsed tangent becomes any frame around N.
  const glm::vec3 n = glm::dot(in.normal, in.normal) > 1e-20f ? glm::normalize(in.normal) : in.to_eye;
  const glm::vec3 t_raw = glm::vec3(in.tangent) - n * glm::dot(n, glm::vec3(in.tangent));
  const glm::vec3 t = glm::dot(t_raw, t_raw) > 1e-20f
                          ? glm::normalize(t_raw)
                          : glm::normalize(glm::cross(n, std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0)));
  const glm::vec3 b = glm::cross(n, t) * in.tangent.w;
  glm::vec3 tn = glm::vec3(sample_texture(asset, m.normal_texture, in.uv, flat)) * 2.0f - 1.0f;
  tn.x *= m.normal_scale;
  tn.y *= m.normal_scale;
  const bool normal_mapped = m.normal_texture != render::kNoTexture;
  s.normal = normal_mapped ? glm::normalize(glm::mat3(t, b, n) * tn) : n;
  if (!in.front_facing) s.normal = -s.normal;

  const glm::vec3 rgb(base);
  s.albedo = material_albedo(rgb, metallic);
  s.spec_intensity = material_spec_intensity(rgb, metallic);
  s.spec_power = material_spec_power(roughness);
  s.sun_occlusion = m.sun_occlusion;
  return s;
}

bool alpha_cut(const render::SceneAsset& asset, const render::MaterialAsset& m, glm::vec2 uv) {
  if (!m.alpha_mask || !(m.alpha_cutoff > 0.0f)) return false;  // the shader's cutoff 0: opaque
  const float alpha = m.base_color.a * sample_texture(asset, m.base_color_texture, uv, glm::vec4(1.0f)).a;
  return alpha < m.alpha_cutoff;
}

}  // namespace halogen::bake
