// See sh.h.
#include "halogen/bake/sh.h"

#include <numbers>

namespace halogen::bake {

std::array<float, kShCoefficients> sh_basis(const glm::vec3& d) {
  const float x = d.x, y = d.y, z = d.z;
  return {0.282094792f,
          0.488602512f * y,
          0.488602512f * z,
          0.488602512f * x,
          1.092548431f * x * y,
          1.092548431f * y * z,
          0.315391565f * (3.0f * z * z - 1.0f),
          1.092548431f * x * z,
          0.546274215f * (x * x - y * y)};
}

void sh_add(Sh9& sh, const glm::vec3& d, const glm::vec3& value, float weight) {
  const auto y = sh_basis(d);
  for (int i = 0; i < kShCoefficients; ++i) sh.c[i] += value * (y[i] * weight);
}

glm::vec3 sh_cosine_mean(const Sh9& sh, const glm::vec3& n) {
  // A_l / pi per band: 1, 2/3, 1/4.
  constexpr float kBand[kShCoefficients] = {1.0f, 2.0f / 3.0f, 2.0f / 3.0f, 2.0f / 3.0f, 0.25f, 0.25f, 0.25f, 0.25f, 0.25f};
  const auto y = sh_basis(n);
  glm::vec3 out(0.0f);
  for (int i = 0; i < kShCoefficients; ++i) out += sh.c[i] * (kBand[i] * y[i]);
  return out;
}

void sh_add_directional(Sh9& sh, const glm::vec3& d, const glm::vec3& color) {
  // A delta of integral pi * color: its cosine mean (1 / pi) * integral(L cos) is color * n.d.
  sh_add(sh, d, color, std::numbers::pi_v<float>);
}

}  // namespace halogen::bake
