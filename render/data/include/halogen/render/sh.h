// Spherical harmonics, bands 0 to 2 (9 real coefficients per colour channel): what the talk's
// light probes store ("sampled and stored as 2nd order spherical harmonics"), what the probe
// baker projects traced radiance onto (bake/probes.h), and what the image-based lighting
// evaluates the diffuse light from (ibl.h). Irradiance follows Ramamoorthi and Hanrahan 2001
// ("An Efficient Representation for Irradiance Environment Maps"): the clamped cosine convolved
// in SH, A0 = pi, A1 = 2 pi / 3, A2 = pi / 4; bands 0 to 2 keep about 1 % average error.
// The basis is the usual real SH in x, y, z of a unit direction, in whatever space the
// coefficients were taken (the bake's world space, Y up; the IBL's view space after sh_rotate).
#pragma once

#include <array>

#include <glm/glm.hpp>

namespace halogen::render {

constexpr int kShCoefficients = 9;

struct Sh9 {
  std::array<glm::vec3, kShCoefficients> c{};  // RGB per coefficient

  Sh9& operator+=(const Sh9& o) {
    for (int i = 0; i < kShCoefficients; ++i) c[i] += o.c[i];
    return *this;
  }
  Sh9& operator*=(float s) {
    for (auto& v : c) v *= s;
    return *this;
  }
  bool operator==(const Sh9&) const = default;
};

// The 9 basis functions at unit direction `d`.
std::array<float, kShCoefficients> sh_basis(const glm::vec3& d);

// Adds radiance `value` arriving from `d`, weighted by `weight` (the solid angle it stands for:
// 4 pi / N for N uniform sphere samples).
void sh_add(Sh9& sh, const glm::vec3& d, const glm::vec3& value, float weight);

// The cosine-weighted mean radiance around normal `n`: irradiance / pi, which is what a surface
// of albedo 1 sends back in the renderer's units (its lights' colour * n.l). Not clamped: a
// ringing SH can go slightly negative far from its light.
glm::vec3 sh_cosine_mean(const Sh9& sh, const glm::vec3& n);

// A directional source (a sun seen from the probe, a point light at a distance) whose cosine
// mean on a surface facing it is `color` * max(n.d, 0), projected exactly (its SH is the delta's).
void sh_add_directional(Sh9& sh, const glm::vec3& d, const glm::vec3& color);

// The SH whose cosine mean is `color` in every direction (a constant ambient term).
Sh9 sh_constant(const glm::vec3& color);

// The same light with its directions turned by the rotation `r` (orthonormal, det +1): the
// result at r * d is `sh` at d. The talk's "rotate into view space" with r the view's rotation.
// Exact for bands 0 to 2 (rotation keeps each band): band 1 turns as a vector, band 2 through
// its values at five fixed directions (r's band-2 matrix in closed form, no Wigner recursion).
Sh9 sh_rotate(const Sh9& sh, const glm::mat3& r);

}  // namespace halogen::render
