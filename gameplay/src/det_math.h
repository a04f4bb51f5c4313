// Sine and cosine from basic IEEE double arithmetic only, for the player's look angles: libm's
// sin/cos may differ in the last bit between C libraries and versions, and a replay must
// reproduce every bit of the simulation anywhere. Private to gameplay/src (player.cpp).
#pragma once

#include <cmath>

namespace halogen::gameplay::detail {

struct SinCos {
  double sin;
  double cos;
};

// |x| up to ~1e6 radians; accurate to ~1e-16 absolute for the angles the player uses (|x| <= 4).
inline SinCos det_sincos(double x) {
  if (!std::isfinite(x)) return {0.0, 1.0};
  // x = k * pi/2 + r, |r| <= pi/4, with pi/2 split in two parts (Cody-Waite).
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kPiOver2Hi = 1.5707963267341256e+00;  // 33 significant bits: k * hi is exact
  constexpr double kPiOver2Lo = 6.0771005065061922e-11;
  const double k = std::floor(x * kTwoOverPi + 0.5);
  const double r = (x - k * kPiOver2Hi) - k * kPiOver2Lo;
  const double r2 = r * r;
  // Taylor series to r^17 / r^18: the remainder is below 1e-19 for |r| <= pi/4.
  double s = 1.0 / 355687428096000.0;  // 1/17!
  s = s * r2 - 1.0 / 1307674368000.0;  // 1/15!
  s = s * r2 + 1.0 / 6227020800.0;
  s = s * r2 - 1.0 / 39916800.0;
  s = s * r2 + 1.0 / 362880.0;
  s = s * r2 - 1.0 / 5040.0;
  s = s * r2 + 1.0 / 120.0;
  s = s * r2 - 1.0 / 6.0;
  const double sin_r = r + r * r2 * s;
  double c = 1.0 / 6402373705728000.0;  // 1/18!
  c = c * r2 - 1.0 / 20922789888000.0;   // 1/16!
  c = c * r2 + 1.0 / 87178291200.0;
  c = c * r2 - 1.0 / 479001600.0;
  c = c * r2 + 1.0 / 3628800.0;
  c = c * r2 - 1.0 / 40320.0;
  c = c * r2 + 1.0 / 720.0;
  c = c * r2 - 1.0 / 24.0;
  c = c * r2 + 0.5;
  const double cos_r = 1.0 - r2 * c;
  const double m = k - 4.0 * std::floor(k * 0.25);  // k mod 4, exact
  if (m == 0.0) return {sin_r, cos_r};
  if (m == 1.0) return {cos_r, -sin_r};
  if (m == 2.0) return {-sin_r, -cos_r};
  return {-cos_r, sin_r};
}

}  // namespace halogen::gameplay::detail
