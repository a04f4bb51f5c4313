// See cascades.h.
#include "halogen/render/cascades.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "halogen/render/error.h"

namespace halogen::render {
namespace {

// Rows of the sun's fixed orientation: x and y across the map, z along the light.
glm::mat3 sun_rotation_rows(const glm::vec3& direction) {
  const glm::vec3 d = glm::normalize(direction);
  const glm::vec3 up = std::abs(d.y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
  const glm::vec3 x = glm::normalize(glm::cross(up, d));
  const glm::vec3 y = glm::cross(d, x);
  return glm::mat3(x, y, d);  // columns; used transposed
}

// world -> light space: q = rotation p + translation.
glm::mat4 light_view(const glm::mat3& rotation, const glm::vec3& translation) {
  glm::mat4 v(rotation);
  v[3] = glm::vec4(translation, 1.0f);
  return v;
}

// Light space -> clip: x, y in [-hx, hx] x [-hy, hy] to [-1, 1]; z in [z0, z1] to [0, 1].
glm::mat4 light_ortho(float hx, float hy, float z0, float z1) {
  glm::mat4 p(1.0f);
  p[0][0] = 1.0f / hx;
  p[1][1] = 1.0f / hy;
  p[2][2] = 1.0f / (z1 - z0);
  p[3][2] = -z0 / (z1 - z0);
  return p;
}

}  // namespace

std::array<float, kMaxCascades> cascade_splits(const CascadeSettings& s, float znear, float zfar) {
  if (s.count < 1 || s.count > kMaxCascades)
    throw Error("sun cascades: count " + std::to_string(s.count) + " is outside 1.." + std::to_string(kMaxCascades));
  if (!(znear > 0.0f) || !(zfar > znear)) throw Error("sun cascades: the view's depth range is empty");
  std::array<float, kMaxCascades> out{};
  bool artist = false;
  for (uint32_t c = 0; c < s.count; ++c) artist |= s.splits[c] != 0.0f;
  if (artist) {
    float previous = znear;
    for (uint32_t c = 0; c < s.count; ++c) {
      if (!std::isfinite(s.splits[c]) || s.splits[c] <= previous)
        throw Error("sun cascades: split " + std::to_string(c) + " (" + std::to_string(s.splits[c]) +
                    ") must be greater than " + std::to_string(previous));
      out[c] = std::min(s.splits[c], zfar);
      previous = s.splits[c];
    }
    return out;
  }
  if (!std::isfinite(s.shadow_distance) || s.shadow_distance <= znear)
    throw Error("sun cascades: shadow distance " + std::to_string(s.shadow_distance) +
                " must be beyond the near plane (" + std::to_string(znear) + ")");
  const float far = std::min(s.shadow_distance, zfar);
  const float lambda = std::clamp(s.split_lambda, 0.0f, 1.0f);
  for (uint32_t c = 0; c < s.count; ++c) {
    const float t = float(c + 1) / float(s.count);
    const float log_split = znear * std::pow(far / znear, t);
    const float linear_split = znear + (far - znear) * t;
    out[c] = lambda * log_split + (1.0f - lambda) * linear_split;
  }
  out[s.count - 1] = far;  // exact, whatever the rounding above
  return out;
}

SliceSphere slice_bounding_sphere(const glm::mat4& proj, float n, float f) {
  // Corners at depth z lie at distance z * k from the axis, k^2 = tan^2(x half-angle) + tan^2(y).
  const float tx = 1.0f / std::abs(proj[0][0]), ty = 1.0f / std::abs(proj[1][1]);
  const float k2 = tx * tx + ty * ty;
  // Centre equidistant from near and far corners, unless that lies beyond the far plane.
  const float c = std::min(f, 0.5f * (f + n) * (1.0f + k2));
  const float near_r2 = (c - n) * (c - n) + n * n * k2;
  const float far_r2 = (f - c) * (f - c) + f * f * k2;
  return {c, std::sqrt(std::max(near_r2, far_r2))};
}

SunShadow compute_sun_shadow(const View& view, const DirectionalLight& sun, uint32_t sun_index,
                             const glm::dvec3& origin) {
  const CascadeSettings& s = sun.cascades;
  if (!(glm::length(sun.direction) > 1e-6f)) throw Error("sun cascades: the sun has no direction");
  SunShadow out;
  out.sun = sun_index;
  out.count = s.count;
  out.split_far = cascade_splits(s, view.znear, view.zfar);
  const glm::mat3 basis = sun_rotation_rows(sun.direction);
  const glm::mat3 rows = glm::transpose(basis);  // world -> light rotation
  const glm::mat4 camera_world = glm::inverse(view.view);
  for (uint32_t c = 0; c < s.count; ++c) {
    const float n = c == 0 ? view.znear : out.split_far[c - 1];
    const float f = out.split_far[c];
    if (s.stabilize) {
      const SliceSphere sphere = slice_bounding_sphere(view.proj, n, f);
      const float r = sphere.radius;
      const float texel = 2.0f * r / float(kCascadeSize);
      const glm::vec3 centre = glm::vec3(camera_world * glm::vec4(0.0f, 0.0f, -sphere.centre_depth, 1.0f));
      // The projected world origin is -centre / texel in texels (light space, before the
      // projection's scale): round it to a whole texel, and the depth offset to whole steps.
      // With a frame origin o the centre's true light-space position is rows o + lc: it is
      // rounded there, in double, and o's part taken off again, so the snapped centre is a
      // small float relative to the frame and a fixed grid point in the world. At o = 0 the
      // matrix is built from those integers and keeps the same bits until the rounding gives
      // another texel.
      const glm::dvec3 true_lc = glm::dmat3(rows) * origin + glm::dvec3(rows * centre);
      const glm::dvec3 texels = glm::round(true_lc / double(texel));
      const glm::vec3 snapped(texels * double(texel) - glm::dmat3(rows) * origin);
      const float margin = texel;  // the sphere is within half a step of the snapped centre
      out.view_proj[c] = light_ortho(r, r, -r - margin, r + margin) * light_view(rows, -snapped);
      out.texel_world[c] = texel;
      out.texel_centre[c] = texels;
    } else {
      // The naive fit: the light-space box of the slice's eight corners. Tighter, but it turns
      // and resizes with the camera, and nothing is snapped: shadows shimmer.
      const float tx = 1.0f / std::abs(view.proj[0][0]), ty = 1.0f / std::abs(view.proj[1][1]);
      glm::vec3 lo(1e30f), hi(-1e30f);
      for (float z : {n, f})
        for (float sx : {-1.0f, 1.0f})
          for (float sy : {-1.0f, 1.0f}) {
            const glm::vec3 world = glm::vec3(camera_world * glm::vec4(sx * z * tx, sy * z * ty, -z, 1.0f));
            const glm::vec3 q = rows * world;
            lo = glm::min(lo, q);
            hi = glm::max(hi, q);
          }
      const glm::vec3 mid = 0.5f * (lo + hi), half = glm::max(0.5f * (hi - lo), glm::vec3(1e-3f));
      out.view_proj[c] = light_ortho(half.x, half.y, -half.z, half.z) * light_view(rows, -mid);
      out.texel_world[c] = 2.0f * std::max(half.x, half.y) / float(kCascadeSize);
    }
  }
  return out;
}

bool cascade_caster_visible(const glm::mat4& m, const glm::vec4& sphere) {
  // Orthographic: clip = m * p exactly (w = 1). Scale of each axis = length of its row.
  const glm::vec4 p = m * glm::vec4(glm::vec3(sphere), 1.0f);
  for (int axis = 0; axis < 3; ++axis) {
    const float scale = glm::length(glm::vec3(m[0][axis], m[1][axis], m[2][axis]));
    const float r = sphere.w * scale;
    if (axis < 2 && std::abs(p[axis]) > 1.0f + r) return false;
    if (axis == 2 && p.z > 1.0f + r) return false;  // beyond the far side; nearer ones cast
  }
  return true;
}

}  // namespace halogen::render
