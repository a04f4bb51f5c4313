// See image_error.h. Every filter here is separable (a sum of products of 1D kernels), so an
// image is filtered row-wise then column-wise with replicated borders.
#include "halogen/render/image_error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "halogen/render/error.h"

namespace halogen::render {
namespace {

constexpr double kPi = 3.14159265358979323846;
// D65 reference white in XYZ.
constexpr std::array<float, 3> kWhite = {0.950428545f, 1.0f, 1.088900371f};

struct Plane {
  uint32_t w = 0, h = 0;
  std::vector<float> v;
  Plane(uint32_t width, uint32_t height) : w(width), h(height), v(std::size_t(width) * height, 0.0f) {}
  float& at(uint32_t x, uint32_t y) { return v[std::size_t(y) * w + x]; }
  float at(uint32_t x, uint32_t y) const { return v[std::size_t(y) * w + x]; }
};

// k is centred: index r is offset 0. Rows, then columns; borders replicate. Both passes run
// their inner loop along a row, so it vectorises.
Plane convolve(const Plane& in, const std::vector<float>& kx, const std::vector<float>& ky) {
  const int rx = int(kx.size() / 2), ry = int(ky.size() / 2);
  const int w = int(in.w), h = int(in.h);
  Plane tmp(in.w, in.h), out(in.w, in.h);
  std::vector<float> padded(std::size_t(w + 2 * rx));
  for (int y = 0; y < h; ++y) {
    const float* row = &in.v[std::size_t(y) * in.w];
    for (int x = -rx; x < w + rx; ++x) padded[std::size_t(x + rx)] = row[std::clamp(x, 0, w - 1)];
    float* dst = &tmp.v[std::size_t(y) * in.w];
    for (int i = 0; i <= 2 * rx; ++i) {
      const float k = kx[std::size_t(i)];
      const float* src = &padded[std::size_t(i)];
      for (int x = 0; x < w; ++x) dst[x] += k * src[x];
    }
  }
  for (int y = 0; y < h; ++y) {
    float* dst = &out.v[std::size_t(y) * in.w];
    for (int i = -ry; i <= ry; ++i) {
      const float k = ky[std::size_t(i + ry)];
      const float* src = &tmp.v[std::size_t(std::clamp(y + i, 0, h - 1)) * in.w];
      for (int x = 0; x < w; ++x) dst[x] += k * src[x];
    }
  }
  return out;
}

float srgb_to_linear(float c) { return c > 0.04045f ? std::pow((c + 0.055f) / 1.055f, 2.4f) : c / 12.92f; }

std::array<float, 3> linear_rgb_to_xyz(const std::array<float, 3>& c) {
  return {0.41239080f * c[0] + 0.35758434f * c[1] + 0.18048079f * c[2],
          0.21263901f * c[0] + 0.71516868f * c[1] + 0.07219232f * c[2],
          0.01933082f * c[0] + 0.11919478f * c[1] + 0.95053215f * c[2]};
}
std::array<float, 3> xyz_to_linear_rgb(const std::array<float, 3>& c) {
  return {3.24100323f * c[0] - 1.53739897f * c[1] - 0.49861589f * c[2],
          -0.96922425f * c[0] + 1.87592998f * c[1] + 0.04155422f * c[2],
          0.05563942f * c[0] - 0.20401121f * c[1] + 1.05714898f * c[2]};
}
// Linear YCxCz: XYZ relative to the white, without L*a*b*'s cube root.
std::array<float, 3> xyz_to_ycxcz(const std::array<float, 3>& c) {
  const float x = c[0] / kWhite[0], y = c[1] / kWhite[1], z = c[2] / kWhite[2];
  return {116.0f * y - 16.0f, 500.0f * (x - y), 200.0f * (y - z)};
}
std::array<float, 3> ycxcz_to_xyz(const std::array<float, 3>& c) {
  const float y = (c[0] + 16.0f) / 116.0f;
  return {(y + c[1] / 500.0f) * kWhite[0], y * kWhite[1], (y - c[2] / 200.0f) * kWhite[2]};
}
std::array<float, 3> xyz_to_hunt_lab(const std::array<float, 3>& c) {
  auto f = [](float t) {
    constexpr float d = 6.0f / 29.0f;
    return t > d * d * d ? std::cbrt(t) : t / (3.0f * d * d) + 4.0f / 29.0f;
  };
  const float fx = f(c[0] / kWhite[0]), fy = f(c[1] / kWhite[1]), fz = f(c[2] / kWhite[2]);
  const float l = 116.0f * fy - 16.0f;
  return {l, 0.01f * l * 500.0f * (fx - fy), 0.01f * l * 200.0f * (fy - fz)};
}
float hyab(const std::array<float, 3>& a, const std::array<float, 3>& b) {
  return std::abs(a[0] - b[0]) + std::hypot(a[1] - b[1], a[2] - b[2]);
}

// The contrast sensitivity filters (the paper's Table 1): per channel a sum of Gaussians
// a * sqrt(pi / b) * exp(-pi^2 d^2 / b) in visual degrees d, normalised to sum 1, over the radius
// the widest of them needs.
struct CsfTerm {
  float a, b;
};
constexpr std::array<std::array<CsfTerm, 2>, 3> kCsf = {{
    {{{1.0f, 0.0047f}, {0.0f, 1e-5f}}},     // achromatic
    {{{1.0f, 0.0053f}, {0.0f, 1e-5f}}},     // red-green
    {{{34.1f, 0.04f}, {13.5f, 0.025f}}},    // blue-yellow
}};

Plane csf_filter(const Plane& in, std::size_t channel, float ppd) {
  const double widest = 0.04;
  const int r = int(std::ceil(3.0 * std::sqrt(widest / (2.0 * kPi * kPi)) * ppd));
  // s(x, y) = sum_k c_k g_k(x) g_k(y): each term separable; the total of the 2D kernel is
  // sum_k c_k (sum g_k)^2.
  std::array<std::vector<float>, 2> g;
  std::array<double, 2> c{}, sums{};
  double total = 0.0;
  for (std::size_t k = 0; k < 2; ++k) {
    const CsfTerm t = kCsf[channel][k];
    c[k] = t.a * std::sqrt(kPi / t.b);
    g[k].resize(std::size_t(2 * r + 1));
    for (int i = -r; i <= r; ++i) {
      const double d = double(i) / ppd;
      g[k][std::size_t(i + r)] = float(std::exp(-kPi * kPi * d * d / t.b));
      sums[k] += g[k][std::size_t(i + r)];
    }
    total += c[k] * sums[k] * sums[k];
  }
  Plane out(in.w, in.h);
  for (std::size_t k = 0; k < 2; ++k) {
    if (kCsf[channel][k].a == 0.0f) continue;
    std::vector<float> gx = g[k];
    for (float& v : gx) v = float(v * c[k] / total);
    const Plane part = convolve(in, gx, g[k]);
    for (std::size_t i = 0; i < out.v.size(); ++i) out.v[i] += part.v[i];
  }
  return out;
}

// The feature detectors along x (transpose for y): first or second derivative of a Gaussian,
// positive weights normalised to sum 1 and negative ones to -1 over the 2D kernel.
void feature_kernels(float ppd, bool point, std::vector<float>& along, std::vector<float>& across) {
  const double sd = 0.5 * 0.082 * ppd;
  const int r = int(std::ceil(3.0 * sd));
  along.assign(std::size_t(2 * r + 1), 0.0f);
  across.assign(std::size_t(2 * r + 1), 0.0f);
  double across_sum = 0.0, pos = 0.0, neg = 0.0;
  for (int i = -r; i <= r; ++i) {
    const double g = std::exp(-double(i) * i / (2.0 * sd * sd));
    const double f = point ? (double(i) * i / (sd * sd) - 1.0) * g : -double(i) * g;
    along[std::size_t(i + r)] = float(f);
    across[std::size_t(i + r)] = float(g);
    across_sum += g;
    (f > 0 ? pos : neg) += std::abs(f);
  }
  for (float& v : along) v = float(v > 0 ? v / (pos * across_sum) : v / (neg * across_sum)) * float(across_sum);
  for (float& v : across) v = float(v / across_sum);
}

void check_pair(const HostImage& a, const HostImage& b) {
  auto ok = [](const HostImage& i) { return i.type == PixelType::u8 && i.channels == 4 && i.pixels.size() == std::size_t(i.width) * i.height * 4; };
  if (!ok(a) || !ok(b)) throw Error("image error: both images must be RGBA8");
  if (a.width != b.width || a.height != b.height)
    throw Error("image error: sizes differ (" + std::to_string(a.width) + "x" + std::to_string(a.height) + " and " +
                std::to_string(b.width) + "x" + std::to_string(b.height) + ")");
}

uint8_t channel(const HostImage& i, std::size_t pixel, std::size_t c) {
  return static_cast<uint8_t>(i.pixels[pixel * 4 + c]);
}

// YCxCz planes of an sRGB RGBA8 image.
std::array<Plane, 3> to_ycxcz(const HostImage& img) {
  std::array<float, 256> lut{};
  for (int i = 0; i < 256; ++i) lut[std::size_t(i)] = srgb_to_linear(float(i) / 255.0f);
  std::array<Plane, 3> p = {Plane(img.width, img.height), Plane(img.width, img.height), Plane(img.width, img.height)};
  for (std::size_t i = 0; i < p[0].v.size(); ++i) {
    const std::array<float, 3> ycc = xyz_to_ycxcz(linear_rgb_to_xyz({lut[channel(img, i, 0)], lut[channel(img, i, 1)], lut[channel(img, i, 2)]}));
    for (std::size_t c = 0; c < 3; ++c) p[c].v[i] = ycc[c];
  }
  return p;
}

struct Prepared {
  std::vector<std::array<float, 3>> lab;  // Hunt-adjusted, after the CSF filters
  Plane edge_x, edge_y, point_x, point_y;
};

Prepared prepare(const HostImage& img, float ppd) {
  const std::array<Plane, 3> ycc = to_ycxcz(img);
  std::array<Plane, 3> filtered = {csf_filter(ycc[0], 0, ppd), csf_filter(ycc[1], 1, ppd), csf_filter(ycc[2], 2, ppd)};
  Plane y(img.width, img.height);
  for (std::size_t i = 0; i < y.v.size(); ++i) y.v[i] = (ycc[0].v[i] + 16.0f) / 116.0f;
  std::vector<float> e_along, e_across, p_along, p_across;
  feature_kernels(ppd, false, e_along, e_across);
  feature_kernels(ppd, true, p_along, p_across);
  Prepared out{{}, convolve(y, e_along, e_across), convolve(y, e_across, e_along), convolve(y, p_along, p_across),
               convolve(y, p_across, p_along)};
  out.lab.resize(y.v.size());
  for (std::size_t i = 0; i < y.v.size(); ++i) {
    std::array<float, 3> rgb = xyz_to_linear_rgb(ycxcz_to_xyz({filtered[0].v[i], filtered[1].v[i], filtered[2].v[i]}));
    for (float& c : rgb) c = std::clamp(c, 0.0f, 1.0f);
    out.lab[i] = xyz_to_hunt_lab(linear_rgb_to_xyz(rgb));
  }
  return out;
}

}  // namespace

FlipResult flip(const HostImage& reference, const HostImage& test, float ppd) {
  check_pair(reference, test);
  if (!(ppd > 0.5f && ppd < 1000.0f)) throw Error("image error: pixels per degree " + std::to_string(ppd) + " is outside (0.5, 1000)");
  const Prepared r = prepare(reference, ppd), t = prepare(test, ppd);
  constexpr float qc = 0.7f, qf = 0.5f, pc = 0.4f, pt = 0.95f;
  const float cmax = std::pow(hyab(xyz_to_hunt_lab(linear_rgb_to_xyz({0, 1, 0})), xyz_to_hunt_lab(linear_rgb_to_xyz({0, 0, 1}))), qc);
  FlipResult out;
  out.width = reference.width;
  out.height = reference.height;
  out.map.resize(r.lab.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < r.lab.size(); ++i) {
    const float e = std::pow(hyab(r.lab[i], t.lab[i]), qc);
    const float colour = e < pc * cmax ? (pt / (pc * cmax)) * e : pt + ((e - pc * cmax) / (cmax - pc * cmax)) * (1.0f - pt);
    const float edges = std::abs(std::hypot(r.edge_x.v[i], r.edge_y.v[i]) - std::hypot(t.edge_x.v[i], t.edge_y.v[i]));
    const float points = std::abs(std::hypot(r.point_x.v[i], r.point_y.v[i]) - std::hypot(t.point_x.v[i], t.point_y.v[i]));
    const float feature = std::pow(std::max(edges, points) / std::sqrt(2.0f), qf);
    const float v = std::clamp(std::pow(colour, 1.0f - feature), 0.0f, 1.0f);
    out.map[i] = v;
    sum += v;
    out.max = std::max(out.max, double(v));
  }
  out.mean = out.map.empty() ? 0.0 : sum / double(out.map.size());
  if (!out.map.empty()) {
    std::vector<float> sorted = out.map;
    const std::size_t k = std::min(sorted.size() - 1, std::size_t(std::ceil(0.99 * double(sorted.size()))) - 1);
    std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(k), sorted.end());
    out.p99 = sorted[k];
  }
  return out;
}

double psnr(const HostImage& reference, const HostImage& test) {
  check_pair(reference, test);
  double se = 0.0;
  const std::size_t n = std::size_t(reference.width) * reference.height;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t c = 0; c < 3; ++c) {
      const double d = double(channel(reference, i, c)) - double(channel(test, i, c));
      se += d * d;
    }
  if (se == 0.0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(255.0 * 255.0 / (se / double(n * 3)));
}

int max_channel_difference(const HostImage& reference, const HostImage& test) {
  check_pair(reference, test);
  int worst = 0;
  const std::size_t n = std::size_t(reference.width) * reference.height;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(channel(reference, i, c)) - int(channel(test, i, c))));
  return worst;
}

HostImage flip_heat_map(const FlipResult& result) {
  HostImage img;
  img.width = result.width;
  img.height = result.height;
  img.pixels.resize(result.map.size() * 4);
  for (std::size_t i = 0; i < result.map.size(); ++i) {
    const float e = result.map[i];  // black -> red -> yellow -> white
    const float rgb[3] = {std::clamp(3.0f * e, 0.0f, 1.0f), std::clamp(3.0f * e - 1.0f, 0.0f, 1.0f), std::clamp(3.0f * e - 2.0f, 0.0f, 1.0f)};
    for (std::size_t c = 0; c < 3; ++c) img.pixels[i * 4 + c] = std::byte(uint8_t(std::lround(rgb[c] * 255.0f)));
    img.pixels[i * 4 + 3] = std::byte(255);
  }
  return img;
}

}  // namespace halogen::render
