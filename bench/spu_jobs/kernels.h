// Plain-data kernels used by the spu_jobs benchmarks and tests: a sphere-frustum cull and a
// linear-blend skin. Input spans in, output spans out, no scheduler inside, so each can be
// tested alone and then split with parallel_for over sub-ranges.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

namespace halogen::jobs::kernels {

struct Plane {
  float nx, ny, nz, d;  // points with n.p + d >= 0 are inside; n is unit length
};
struct Frustum {
  Plane planes[6];
};
struct Sphere {
  float x, y, z, radius;
};

// Column-major 4x4, like GLM and GLSL.
struct Mat4 {
  float m[16];
};

// Gribb-Hartmann: the six planes of a view-projection matrix (clip space -w..w).
inline Frustum frustum_from_matrix(const Mat4& vp) {
  auto row = [&](int r, int c) { return vp.m[c * 4 + r]; };
  Frustum f{};
  for (int i = 0; i < 6; ++i) {
    const int axis = i / 2;
    const float sign = (i % 2 == 0) ? 1.0f : -1.0f;
    float a = row(3, 0) + sign * row(axis, 0);
    float b = row(3, 1) + sign * row(axis, 1);
    float c = row(3, 2) + sign * row(axis, 2);
    float d = row(3, 3) + sign * row(axis, 3);
    const float len = std::sqrt(a * a + b * b + c * c);
    f.planes[i] = Plane{a / len, b / len, c / len, d / len};
  }
  return f;
}

// Right-handed perspective looking down -z (GLM's perspectiveRH_NO), times identity view.
inline Mat4 perspective(float fov_y_radians, float aspect, float z_near, float z_far) {
  const float t = 1.0f / std::tan(fov_y_radians * 0.5f);
  Mat4 p{};
  p.m[0] = t / aspect;
  p.m[5] = t;
  p.m[10] = -(z_far + z_near) / (z_far - z_near);
  p.m[11] = -1.0f;
  p.m[14] = -(2.0f * z_far * z_near) / (z_far - z_near);
  return p;
}

// visible[i] = 1 when sphere i touches the frustum (conservative near corners), else 0.
inline void cull_spheres(const Frustum& frustum, std::span<const Sphere> spheres,
                         std::span<std::uint8_t> visible) {
  // Local copy: stores through uint8_t* may alias anything, which would force the planes to be
  // reloaded for every sphere. Branch-free so the compiler can vectorise over spheres.
  const Frustum f = frustum;
  const std::size_t n = spheres.size() < visible.size() ? spheres.size() : visible.size();
  const Sphere* in = spheres.data();
  std::uint8_t* out = visible.data();
  for (std::size_t i = 0; i < n; ++i) {
    const Sphere s = in[i];
    int inside = 1;
    for (const Plane& p : f.planes) {
      inside &= static_cast<int>(p.nx * s.x + p.ny * s.y + p.nz * s.z + p.d >= -s.radius);
    }
    out[i] = static_cast<std::uint8_t>(inside);
  }
}

struct SkinVertex {
  float position[3];
  float normal[3];
  std::uint16_t joints[4];
  float weights[4];  // sum to 1
};
struct SkinnedVertex {
  float position[3];
  float normal[3];
};

// out[i] = sum_k w_k * palette[j_k] * in[i] (normals with the same blended matrix, then
// renormalised; fine for rigid-ish palettes, which is what games ship).
inline void skin_vertices(std::span<const Mat4> palette, std::span<const SkinVertex> in,
                          std::span<SkinnedVertex> out) {
  const std::size_t n = in.size() < out.size() ? in.size() : out.size();
  for (std::size_t i = 0; i < n; ++i) {
    const SkinVertex& v = in[i];
    float m[12] = {};  // blended 3x4 (upper rows of the column-major mat4)
    for (int k = 0; k < 4; ++k) {
      const float w = v.weights[k];
      const float* j = palette[v.joints[k]].m;
      for (int c = 0; c < 4; ++c) {
        m[c * 3 + 0] += w * j[c * 4 + 0];
        m[c * 3 + 1] += w * j[c * 4 + 1];
        m[c * 3 + 2] += w * j[c * 4 + 2];
      }
    }
    const float px = v.position[0], py = v.position[1], pz = v.position[2];
    const float nx = v.normal[0], ny = v.normal[1], nz = v.normal[2];
    SkinnedVertex& o = out[i];
    for (int r = 0; r < 3; ++r) {
      o.position[r] = m[0 + r] * px + m[3 + r] * py + m[6 + r] * pz + m[9 + r];
      o.normal[r] = m[0 + r] * nx + m[3 + r] * ny + m[6 + r] * nz;
    }
    const float len2 = o.normal[0] * o.normal[0] + o.normal[1] * o.normal[1] + o.normal[2] * o.normal[2];
    const float inv = len2 > 0.0f ? 1.0f / std::sqrt(len2) : 0.0f;
    o.normal[0] *= inv;
    o.normal[1] *= inv;
    o.normal[2] *= inv;
  }
}

}  // namespace halogen::jobs::kernels
