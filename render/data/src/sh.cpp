// See sh.h.
#include "halogen/render/sh.h"

#include <cmath>
#include <numbers>

namespace halogen::render {

namespace {

constexpr float kY00 = 0.282094792f;

// Band 2's five basis functions at `d` (sh_basis's entries 4 to 8), in double.
std::array<double, 5> band2(const glm::dvec3& d) {
  const double x = d.x, y = d.y, z = d.z;
  return {1.092548431 * x * y, 1.092548431 * y * z, 0.315391565 * (3.0 * z * z - 1.0), 1.092548431 * x * z,
          0.546274215 * (x * x - y * y)};
}

// Five directions at which band 2's functions are linearly independent (the matrix of their
// values is invertible), and that matrix's inverse: a band-2 function is fixed by its values
// there, so a rotated one's coefficients are the inverse times the original's values at the
// directions turned back.
struct Band2Frame {
  std::array<glm::dvec3, 5> n;
  double inverse[5][5];

  Band2Frame() {
    const double s = std::numbers::sqrt2 / 2.0;
    n = {glm::dvec3(1, 0, 0), glm::dvec3(0, 0, 1), glm::dvec3(s, s, 0), glm::dvec3(s, 0, s), glm::dvec3(0, s, s)};
    double a[5][10];
    for (int k = 0; k < 5; ++k) {
      const auto y = band2(n[k]);
      for (int m = 0; m < 5; ++m) a[k][m] = y[m], a[k][5 + m] = k == m ? 1.0 : 0.0;
    }
    for (int col = 0; col < 5; ++col) {  // Gauss-Jordan with partial pivoting
      int pivot = col;
      for (int r = col + 1; r < 5; ++r)
        if (std::abs(a[r][col]) > std::abs(a[pivot][col])) pivot = r;
      for (int c = 0; c < 10; ++c) std::swap(a[col][c], a[pivot][c]);
      const double p = a[col][col];
      for (int c = 0; c < 10; ++c) a[col][c] /= p;
      for (int r = 0; r < 5; ++r)
        if (r != col) {
          const double f = a[r][col];
          for (int c = 0; c < 10; ++c) a[r][c] -= f * a[col][c];
        }
    }
    for (int r = 0; r < 5; ++r)
      for (int c = 0; c < 5; ++c) inverse[r][c] = a[r][5 + c];
  }
};

const Band2Frame& band2_frame() {
  static const Band2Frame frame;
  return frame;
}

}  // namespace

std::array<float, kShCoefficients> sh_basis(const glm::vec3& d) {
  const float x = d.x, y = d.y, z = d.z;
  return {kY00,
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

Sh9 sh_constant(const glm::vec3& color) {
  Sh9 sh;
  sh.c[0] = color / kY00;
  return sh;
}

Sh9 sh_rotate(const Sh9& sh, const glm::mat3& r) {
  Sh9 out;
  out.c[0] = sh.c[0];
  // Band 1 is k * dot(v, d) with v = (c3, c1, c2) in x, y, z: turned, it is k * dot(r v, d).
  const glm::dmat3 rd(r);
  for (int ch = 0; ch < 3; ++ch) {
    const glm::dvec3 v = rd * glm::dvec3(sh.c[3][ch], sh.c[1][ch], sh.c[2][ch]);
    out.c[3][ch] = float(v.x), out.c[1][ch] = float(v.y), out.c[2][ch] = float(v.z);
  }
  // Band 2: the result's values at the frame's directions n_k are the original's at r^T n_k.
  const Band2Frame& f = band2_frame();
  const glm::dmat3 back = glm::transpose(rd);
  double values[5][3];
  for (int k = 0; k < 5; ++k) {
    const auto y = band2(back * f.n[k]);
    for (int ch = 0; ch < 3; ++ch) {
      values[k][ch] = 0.0;
      for (int m = 0; m < 5; ++m) values[k][ch] += y[m] * sh.c[4 + m][ch];
    }
  }
  for (int m = 0; m < 5; ++m)
    for (int ch = 0; ch < 3; ++ch) {
      double c = 0.0;
      for (int k = 0; k < 5; ++k) c += f.inverse[m][k] * values[k][ch];
      out.c[4 + m][ch] = float(c);
    }
  return out;
}

}  // namespace halogen::render
