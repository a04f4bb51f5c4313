// See collision.h. Layout of this file: validation helpers, the narrow phase (closest points,
// ray-triangle, capsule sweep against one triangle), geometry input, the BVH build, the
// queries. All narrow-phase arithmetic is double precision on the float-stored vertices.
#include "halogen/gameplay/collision.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace halogen::gameplay {

namespace {

using glm::dvec3;

constexpr double kMaxCoord = kMaxCoordinate;
constexpr int kSweepIterations = 48;  // Newton steps per triangle; only grazing contacts need many
constexpr uint32_t kBins = 16;
constexpr uint32_t kSahDepth = 40;    // below this depth, median splits (bounds the depth)
constexpr int kStackSize = 128;

// Relative float slack a sweep keeps: ~2.5 ulps of a float coordinate.
constexpr double kFloatSlack = 3e-7;

double max_abs(const dvec3& p, const dvec3& q) {
  const dvec3 m = glm::max(glm::abs(p), glm::abs(q));
  return std::max({m.x, m.y, m.z});
}

bool finite_in_range(double v) { return std::isfinite(v) && std::fabs(v) <= kMaxCoord; }
bool finite_in_range(const dvec3& v) { return finite_in_range(v.x) && finite_in_range(v.y) && finite_in_range(v.z); }
bool finite_in_range(const glm::vec3& v) { return finite_in_range(dvec3(v)); }

dvec3 d3(const glm::vec3& v) { return dvec3(v); }

// ---- narrow phase -------------------------------------------------------------------------

// Ericson, Real-Time Collision Detection 5.1.5.
dvec3 closest_on_triangle(const dvec3& p, const dvec3& a, const dvec3& b, const dvec3& c) {
  const dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const dvec3 bp = p - b;
  const double d3v = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3v >= 0.0 && d4 <= d3v) return b;
  const double vc = d1 * d4 - d3v * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3v <= 0.0) return a + ab * (d1 / (d1 - d3v));
  const dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));
  const double va = d3v * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3v) >= 0.0 && (d5 - d6) >= 0.0)
    return b + (c - b) * ((d4 - d3v) / ((d4 - d3v) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Ericson 5.1.9: closest points of segments [p1, q1] and [p2, q2].
void closest_segment_segment(const dvec3& p1, const dvec3& q1, const dvec3& p2, const dvec3& q2, dvec3& c1,
                             dvec3& c2) {
  constexpr double eps = 1e-24;
  const dvec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = glm::dot(d1, d1), e = glm::dot(d2, d2), f = glm::dot(d2, r);
  double s = 0.0, t = 0.0;
  if (a <= eps && e <= eps) {
  } else if (a <= eps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = glm::dot(d1, r);
    if (e <= eps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = glm::dot(d1, d2);
      const double denom = a * e - b * b;
      s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  c1 = p1 + d1 * s;
  c2 = p2 + d2 * t;
}

struct Closest {
  double dist2;
  dvec3 on_segment;
  dvec3 on_triangle;
};

// Closest points of segment [p, q] and triangle abc. The candidates are tried in a fixed
// order and the first minimum kept, so the answer is a pure function of the inputs.
Closest closest_segment_triangle(const dvec3& p, const dvec3& q, const dvec3& a, const dvec3& b, const dvec3& c) {
  // The segment crossing the triangle's interior: distance 0.
  const dvec3 n = glm::cross(b - a, c - a);
  const double dp = glm::dot(p - a, n), dq = glm::dot(q - a, n);
  if (dp != dq && !((dp > 0.0 && dq > 0.0) || (dp < 0.0 && dq < 0.0))) {
    const dvec3 x = p + (q - p) * (dp / (dp - dq));
    if (glm::dot(glm::cross(b - a, x - a), n) >= 0.0 && glm::dot(glm::cross(c - b, x - b), n) >= 0.0 &&
        glm::dot(glm::cross(a - c, x - c), n) >= 0.0)
      return {0.0, x, x};
  }
  Closest best;
  best.on_segment = p;
  best.on_triangle = closest_on_triangle(p, a, b, c);
  best.dist2 = glm::dot(p - best.on_triangle, p - best.on_triangle);
  auto consider = [&](const dvec3& s, const dvec3& t) {
    const double d2 = glm::dot(s - t, s - t);
    if (d2 < best.dist2) best = {d2, s, t};
  };
  if (q != p) consider(q, closest_on_triangle(q, a, b, c));
  const dvec3* edges[3][2] = {{&a, &b}, {&b, &c}, {&c, &a}};
  for (const auto& e : edges) {
    dvec3 s, t;
    closest_segment_segment(p, q, *e[0], *e[1], s, t);
    consider(s, t);
  }
  return best;
}

// Direction from the triangle to the segment at their closest points; when they touch or
// cross, the face normal on the side of the segment's midpoint.
dvec3 separating_normal(const Closest& cl, double dist, const dvec3& p, const dvec3& q, const dvec3& a,
                        const dvec3& b, const dvec3& c) {
  if (dist > 1e-12) return (cl.on_segment - cl.on_triangle) / dist;
  dvec3 n = glm::normalize(glm::cross(b - a, c - a));
  if (glm::dot((p + q) * 0.5 - a, n) < 0.0) n = -n;
  return n;
}

// Möller-Trumbore, both faces. Negated comparisons so NaN never passes.
bool ray_triangle(const dvec3& o, const dvec3& d, const dvec3& a, const dvec3& b, const dvec3& c, double& t) {
  const dvec3 e1 = b - a, e2 = c - a;
  const dvec3 pvec = glm::cross(d, e2);
  const double det = glm::dot(e1, pvec);
  if (det == 0.0) return false;
  const double inv = 1.0 / det;
  const dvec3 tvec = o - a;
  const double u = glm::dot(tvec, pvec) * inv;
  if (!(u >= 0.0 && u <= 1.0)) return false;
  const dvec3 qvec = glm::cross(tvec, e1);
  const double v = glm::dot(d, qvec) * inv;
  if (!(v >= 0.0 && u + v <= 1.0)) return false;
  t = glm::dot(e2, qvec) * inv;
  return std::isfinite(t);
}

struct SweepResult {
  double time;
  dvec3 point;
  dvec3 normal;
  bool started_overlapping;
};

// First time in [0, t_limit] at which segment [p, q] moved by time * motion comes within
// radius + min_gap of triangle abc (min_gap: gap_floor plus float slack at the position
// reached). The distance from the moving segment to the triangle is a convex function of time
// (the distance of a point moving on a line to the convex set triangle - segment), so Newton's
// method started before the root approaches it from the left and never passes it: every time
// tried is a position that does not overlap, and the one returned leaves a gap in
// [min_gap, min_gap + tolerance].
bool sweep_triangle(const dvec3& p, const dvec3& q, double radius, double gap_floor, double max_gap,
                    const dvec3& motion, const dvec3& a, const dvec3& b, const dvec3& c, double t_limit,
                    SweepResult& out) {
  const double tol = CollisionWorld::sweep_tolerance();
  {
    // Cheap reject: the swept capsule (hull of the four end points, grown by the radius)
    // stays on one side of the triangle's plane, further than it could ever report.
    const dvec3 n = glm::cross(b - a, c - a);
    const double reach = (radius + max_gap) * glm::length(n);
    const double d0 = glm::dot(p - a, n), d1 = glm::dot(q - a, n);
    const double d2 = d0 + glm::dot(motion, n), d3v = d1 + glm::dot(motion, n);
    if ((d0 > reach && d1 > reach && d2 > reach && d3v > reach) ||
        (d0 < -reach && d1 < -reach && d2 < -reach && d3v < -reach))
      return false;
  }
  double t = 0.0;
  for (int iter = 0; iter < kSweepIterations; ++iter) {
    const dvec3 pt = p + motion * t, qt = q + motion * t;
    const Closest cl = closest_segment_triangle(pt, qt, a, b, c);
    const double dist = std::sqrt(cl.dist2);
    const dvec3 n = separating_normal(cl, dist, pt, qt, a, b, c);
    const double gap = dist - radius;
    const double rate = glm::dot(motion, n);  // d(dist)/d(time)
    // Float slack where the caller will compute this position: a few ulps of its coordinates.
    const double min_gap = gap_floor + kFloatSlack * std::max(max_abs(pt, qt), glm::length(motion) * t);
    if (t == 0.0 && gap < 0.0) {
      if (!(rate < 0.0)) return false;  // already overlapping, and the motion leads out
      out = {0.0, cl.on_triangle, n, true};
      return true;
    }
    if (gap - min_gap <= tol || iter == kSweepIterations - 1) {
      // (Out of iterations only on grazing contacts: the time reached is still before contact.)
      if (t == 0.0 && !(rate < 0.0)) return false;  // within the gap already, but leaving
      out = {t, cl.on_triangle, n, false};
      return true;
    }
    if (!(rate < 0.0)) return false;  // convex: never closer than now
    t += (gap - min_gap) / -rate;
    if (!(t <= t_limit)) return false;
  }
  return false;
}

// An upper bound of the gap a sweep leaves (for the broad phase's boxes).
double sweep_max_gap(const dvec3& p, const dvec3& q, const dvec3& motion) {
  return 2.0 * CollisionWorld::sweep_tolerance() +
         kFloatSlack * (std::max(max_abs(p, q), max_abs(p + motion, q + motion)) + glm::length(motion));
}

// Largest float not above x (a sweep's time and distance must not overshoot the double result).
float round_down(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -INFINITY);
  return f;
}

// Slab test of the ray o + t * d, t in [0, t_max], against [lo, hi]; `inv` is 1 / d per
// axis, where a zero component of d counts as 1e-300 (see slab_inverse): the slabs it is
// parallel to then give +-1e300-scaled times, never NaN, and the answer is the exact one
// for a parallel ray. Returns the entry time or a negative value for a miss. Branch-free.
inline double ray_box(const dvec3& o, const dvec3& inv, const dvec3& lo, const dvec3& hi, double t_max) {
  const dvec3 ta = (lo - o) * inv, tb = (hi - o) * inv;
  const dvec3 near = glm::min(ta, tb), far = glm::max(ta, tb);
  const double t0 = std::max(std::max(near.x, near.y), std::max(near.z, 0.0));
  const double t1 = std::min(std::min(far.x, far.y), std::min(far.z, t_max));
  return t0 <= t1 ? t0 : -1.0;
}

dvec3 slab_inverse(const dvec3& d) {
  dvec3 inv;
  for (int i = 0; i < 3; ++i) inv[i] = 1.0 / (d[i] != 0.0 ? d[i] : 1e-300);
  return inv;
}

// Node boxes are padded so that rounding in the slab test can never reject a box that holds a
// hit (a wall's triangles lie exactly on their flat box).
float pad_for(float lo, float hi) {
  const float scale = std::max(std::fabs(lo), std::fabs(hi));
  return std::max(1e-4f, scale * 4e-7f);
}

struct Bounds3 {
  glm::vec3 lo{INFINITY};
  glm::vec3 hi{-INFINITY};
  void grow(const glm::vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void grow(const Bounds3& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  float area() const {
    if (lo.x > hi.x) return 0.0f;
    const glm::vec3 e = hi - lo;
    return 2.0f * (e.x * e.y + e.y * e.z + e.z * e.x);
  }
};

Bounds3 triangle_bounds(const glm::vec3* v) {
  Bounds3 b;
  b.grow(v[0]);
  b.grow(v[1]);
  b.grow(v[2]);
  return b;
}

bool valid_capsule(const Capsule& c) {
  return finite_in_range(c.a) && finite_in_range(c.b) && std::isfinite(c.radius) && c.radius >= 0.0f &&
         c.radius <= kMaxCoordinate;
}

// The tie rule of every closest-hit query: nearer, or as near with a lower triangle id. The
// initial best is (limit, ~0u), so a hit exactly at the limit still counts.
bool closer(double t, uint32_t id, double best_t, uint32_t best_id) {
  return t < best_t || (t == best_t && id < best_id);
}

uint64_t fnv1a(uint64_t h, const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    h ^= bytes[i];
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

// ---- geometry input ------------------------------------------------------------------------

void CollisionWorld::add_triangle(const dvec3& a, const dvec3& b, const dvec3& c, uint32_t instance) {
  if (!finite_in_range(a) || !finite_in_range(b) || !finite_in_range(c)) {
    ++stats_.skipped_invalid;
    return;
  }
  const glm::vec3 fa(a), fb(b), fc(c);
  // Degeneracy is judged on the stored (float) vertices: zero area, or a sliver whose height
  // is below 1e-7 of its longest edge.
  const dvec3 ea = d3(fb) - d3(fa), eb = d3(fc) - d3(fa), ec = d3(fc) - d3(fb);
  const double longest2 = std::max({glm::dot(ea, ea), glm::dot(eb, eb), glm::dot(ec, ec)});
  const double cross_len = glm::length(glm::cross(ea, eb));
  if (!(cross_len > 1e-7 * longest2) || !(longest2 > 0.0)) {
    ++stats_.skipped_degenerate;
    return;
  }
  triangles_.insert(triangles_.end(), {fa, fb, fc});
  triangle_instance_.push_back(instance);
  built_ = false;
}

uint32_t CollisionWorld::add_mesh(const render::SceneAsset& scene, uint32_t mesh, const glm::mat4& world,
                                  uint64_t user_id) {
  const auto instance = static_cast<uint32_t>(instance_user_ids_.size());
  instance_user_ids_.push_back(user_id);
  stats_.instances = instances();
  built_ = false;
  if (mesh >= scene.meshes.size()) return instance;
  const glm::dmat4 w(world);
  for (const render::PrimitiveAsset& prim : scene.meshes[mesh].primitives) {
    const uint64_t end = uint64_t{prim.first_index} + prim.index_count;
    if (end > scene.indices.size()) {
      stats_.skipped_invalid += prim.index_count / 3;
      continue;
    }
    for (uint32_t k = 0; k + 3 <= prim.index_count; k += 3) {
      dvec3 v[3];
      bool ok = true;
      for (int j = 0; j < 3; ++j) {
        const int64_t vi = int64_t{prim.vertex_offset} + scene.indices[prim.first_index + k + j];
        if (vi < 0 || vi >= static_cast<int64_t>(scene.vertices.size())) {
          ok = false;
          break;
        }
        const glm::dvec4 p = w * glm::dvec4(d3(scene.vertices[static_cast<std::size_t>(vi)].position), 1.0);
        v[j] = dvec3(p);
      }
      if (!ok) {
        ++stats_.skipped_invalid;
        continue;
      }
      add_triangle(v[0], v[1], v[2], instance);
    }
  }
  return instance;
}

uint32_t CollisionWorld::add_scene_instance(const render::SceneAsset& scene, uint32_t instance, uint64_t user_id) {
  if (instance >= scene.instances.size()) {
    // An instance that does not exist adds an empty one, so indices stay in step with the asset.
    return add_triangles({}, {}, glm::mat4(1.0f), user_id);
  }
  const render::InstanceAsset& inst = scene.instances[instance];
  return add_mesh(scene, inst.mesh, inst.world, user_id);
}

uint32_t CollisionWorld::add_scene(const render::SceneAsset& scene, uint64_t user_id) {
  const uint32_t first = instances();
  for (uint32_t i = 0; i < scene.instances.size(); ++i) add_scene_instance(scene, i, user_id);
  return first;
}

uint32_t CollisionWorld::add_box(const glm::vec3& h, const glm::mat4& world, uint64_t user_id) {
  const glm::vec3 corners[8] = {{-h.x, -h.y, -h.z}, {h.x, -h.y, -h.z}, {h.x, h.y, -h.z}, {-h.x, h.y, -h.z},
                                {-h.x, -h.y, h.z},  {h.x, -h.y, h.z},  {h.x, h.y, h.z},  {-h.x, h.y, h.z}};
  // Two triangles per face, counter-clockwise seen from outside.
  static constexpr uint32_t kIndices[36] = {
      0, 3, 2, 0, 2, 1,  // -Z
      4, 5, 6, 4, 6, 7,  // +Z
      0, 4, 7, 0, 7, 3,  // -X
      1, 2, 6, 1, 6, 5,  // +X
      0, 1, 5, 0, 5, 4,  // -Y
      3, 7, 6, 3, 6, 2,  // +Y
  };
  return add_triangles(corners, kIndices, world, user_id);
}

uint32_t CollisionWorld::add_triangles(std::span<const glm::vec3> positions, std::span<const uint32_t> indices,
                                       const glm::mat4& world, uint64_t user_id) {
  const auto instance = static_cast<uint32_t>(instance_user_ids_.size());
  instance_user_ids_.push_back(user_id);
  stats_.instances = instances();
  built_ = false;
  const glm::dmat4 w(world);
  for (std::size_t k = 0; k + 3 <= indices.size(); k += 3) {
    if (indices[k] >= positions.size() || indices[k + 1] >= positions.size() || indices[k + 2] >= positions.size()) {
      ++stats_.skipped_invalid;
      continue;
    }
    dvec3 v[3];
    for (int j = 0; j < 3; ++j) v[j] = dvec3(w * glm::dvec4(d3(positions[indices[k + j]]), 1.0));
    add_triangle(v[0], v[1], v[2], instance);
  }
  return instance;
}

std::span<const glm::vec3> CollisionWorld::triangle_vertices(uint32_t triangle) const {
  if (triangle >= triangle_count()) throw std::out_of_range("CollisionWorld::triangle_vertices: no such triangle");
  return {triangles_.data() + 3 * std::size_t{triangle}, 3};
}

// ---- BVH -----------------------------------------------------------------------------------

void CollisionWorld::build() {
  nodes_.clear();
  leaf_triangles_.clear();
  stats_.triangles = triangle_count();
  stats_.bvh_nodes = stats_.bvh_depth = stats_.bvh_max_leaf = 0;
  const uint32_t n = triangle_count();
  if (n > 0) {
    std::vector<glm::vec3> centroids(n);
    std::vector<uint32_t> order(n);
    for (uint32_t i = 0; i < n; ++i) {
      const glm::vec3* v = &triangles_[3 * std::size_t{i}];
      // Bounds centre rather than vertex mean: exact in float, and what the SAH bins see.
      const Bounds3 b = triangle_bounds(v);
      centroids[i] = (b.lo + b.hi) * 0.5f;
      order[i] = i;
    }
    nodes_.reserve(2 * std::size_t{n} / kLeafSize + 1);
    build_node(0, n, 0, centroids, order);
    leaf_triangles_.reserve(n);
    for (uint32_t id : order) {
      const glm::vec3* v = &triangles_[3 * std::size_t{id}];
      leaf_triangles_.push_back({v[0], v[1], v[2], id});
    }
  }
  stats_.bvh_nodes = static_cast<uint32_t>(nodes_.size());
  built_ = true;
}

uint32_t CollisionWorld::build_node(uint32_t first, uint32_t count, uint32_t depth, std::vector<glm::vec3>& centroids,
                                    std::vector<uint32_t>& order) {
  const auto index = static_cast<uint32_t>(nodes_.size());
  nodes_.push_back({});
  stats_.bvh_depth = std::max(stats_.bvh_depth, depth + 1);
  Bounds3 bounds, cbounds;
  for (uint32_t i = first; i < first + count; ++i) {
    bounds.grow(triangle_bounds(&triangles_[3 * std::size_t{order[i]}]));
    cbounds.grow(centroids[order[i]]);
  }
  for (int a = 0; a < 3; ++a) {
    const float pad = pad_for(bounds.lo[a], bounds.hi[a]);
    bounds.lo[a] -= pad;
    bounds.hi[a] += pad;
  }
  nodes_[index].min = bounds.lo;
  nodes_[index].max = bounds.hi;
  if (count <= kLeafSize) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    stats_.bvh_max_leaf = std::max(stats_.bvh_max_leaf, count);
    return index;
  }

  const glm::vec3 extent = cbounds.hi - cbounds.lo;
  int axis = 0;
  if (extent.y > extent[axis]) axis = 1;
  if (extent.z > extent[axis]) axis = 2;
  uint32_t mid = first + count / 2;
  auto* begin = order.data() + first;
  auto* end = begin + count;
  if (extent[axis] > 0.0f && depth < kSahDepth) {
    // Binned SAH along the widest centroid axis.
    struct Bin {
      Bounds3 b;
      uint32_t n = 0;
    };
    Bin bins[kBins];
    const float lo = cbounds.lo[axis];
    const float scale = static_cast<float>(kBins) / extent[axis];
    auto bin_of = [&](uint32_t id) {
      const float f = (centroids[id][axis] - lo) * scale;
      return std::min<uint32_t>(kBins - 1, f > 0.0f ? static_cast<uint32_t>(f) : 0u);
    };
    for (uint32_t i = first; i < first + count; ++i) {
      Bin& bin = bins[bin_of(order[i])];
      bin.b.grow(triangle_bounds(&triangles_[3 * std::size_t{order[i]}]));
      ++bin.n;
    }
    float right_area[kBins];
    uint32_t right_n[kBins];
    Bounds3 acc;
    uint32_t acc_n = 0;
    for (uint32_t k = kBins - 1; k > 0; --k) {
      acc.grow(bins[k].b);
      acc_n += bins[k].n;
      right_area[k] = acc.area();
      right_n[k] = acc_n;
    }
    float best_cost = INFINITY;
    uint32_t best_split = 0;
    acc = {};
    acc_n = 0;
    for (uint32_t k = 1; k < kBins; ++k) {
      acc.grow(bins[k - 1].b);
      acc_n += bins[k - 1].n;
      if (acc_n == 0 || right_n[k] == 0) continue;
      const float cost = acc.area() * static_cast<float>(acc_n) + right_area[k] * static_cast<float>(right_n[k]);
      if (cost < best_cost) {
        best_cost = cost;
        best_split = k;
      }
    }
    if (best_split > 0) {
      auto* split = std::stable_partition(begin, end, [&](uint32_t id) { return bin_of(id) < best_split; });
      mid = static_cast<uint32_t>(split - order.data());
    }
  } else if (extent[axis] > 0.0f) {
    // Deep: object median, ties by id, so the depth stays bounded.
    std::stable_sort(begin, end, [&](uint32_t x, uint32_t y) {
      return centroids[x][axis] < centroids[y][axis] || (centroids[x][axis] == centroids[y][axis] && x < y);
    });
  }
  // (All centroids equal: split the range in the middle, the order is already deterministic.)
  build_node(first, mid - first, depth + 1, centroids, order);
  const uint32_t right = build_node(mid, first + count - mid, depth + 1, centroids, order);
  nodes_[index].first = right;
  nodes_[index].count = 0;
  return index;
}

uint64_t CollisionWorld::bvh_hash() const {
  uint64_t h = 1469598103934665603ull;
  if (!nodes_.empty()) h = fnv1a(h, nodes_.data(), nodes_.size() * sizeof(Node));
  if (!leaf_triangles_.empty()) h = fnv1a(h, leaf_triangles_.data(), leaf_triangles_.size() * sizeof(LeafTriangle));
  return h;
}

static_assert(sizeof(CollisionWorld::Node) == 32);
static_assert(sizeof(CollisionWorld::LeafTriangle) == 40);

void CollisionWorld::require_built() const {
  if (!built_) throw std::logic_error("CollisionWorld: geometry was added since the last build(); call build()");
}

// ---- queries -------------------------------------------------------------------------------

RayHit CollisionWorld::make_ray_hit(uint32_t id, double t, const dvec3& o, const dvec3& d) const {
  const glm::vec3* v = &triangles_[3 * std::size_t{id}];
  dvec3 n = glm::normalize(glm::cross(d3(v[1]) - d3(v[0]), d3(v[2]) - d3(v[0])));
  if (glm::dot(n, d) > 0.0) n = -n;
  RayHit hit;
  hit.triangle = id;
  hit.instance = triangle_instance_[id];
  hit.user_id = instance_user_ids_[hit.instance];
  hit.distance = static_cast<float>(t);
  hit.point = glm::vec3(o + d * t);
  hit.normal = glm::vec3(n);
  return hit;
}

namespace {

struct RayQuery {
  dvec3 o, d, inv;
  double t_max;
};

bool make_ray(const glm::vec3& origin, const glm::vec3& direction, float max_distance, RayQuery& q) {
  if (!finite_in_range(origin) || !finite_in_range(direction) || !(max_distance >= 0.0f)) return false;
  const dvec3 d = d3(direction);
  const double len = glm::length(d);
  if (!(len > 1e-12)) return false;
  q.o = d3(origin);
  q.d = d / len;
  q.inv = slab_inverse(q.d);
  q.t_max = std::min<double>(max_distance, 4.0 * kMaxCoord);
  return true;
}

}  // namespace

std::optional<RayHit> CollisionWorld::raycast(const glm::vec3& origin, const glm::vec3& direction,
                                              float max_distance) const {
  require_built();
  RayQuery q;
  if (nodes_.empty() || !make_ray(origin, direction, max_distance, q)) return std::nullopt;
  double best_t = q.t_max;
  uint32_t best_id = ~0u;
  uint32_t stack[kStackSize];
  int top = 0;
  if (ray_box(q.o, q.inv, d3(nodes_[0].min), d3(nodes_[0].max), best_t) < 0.0) return std::nullopt;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (node.count > 0) {
      for (uint32_t i = node.first; i < node.first + node.count; ++i) {
        const LeafTriangle& tri = leaf_triangles_[i];
        double t;
        if (ray_triangle(q.o, q.d, d3(tri.v0), d3(tri.v1), d3(tri.v2), t) && t >= 0.0 &&
            closer(t, tri.id, best_t, best_id)) {
          best_t = t;
          best_id = tri.id;
        }
      }
      continue;
    }
    const uint32_t children[2] = {static_cast<uint32_t>(&node - nodes_.data()) + 1, node.first};
    double entry[2];
    for (int k = 0; k < 2; ++k)
      entry[k] = ray_box(q.o, q.inv, d3(nodes_[children[k]].min), d3(nodes_[children[k]].max), best_t);
    // Push the farther child first so the nearer is visited first.
    const int near = entry[1] >= 0.0 && (entry[0] < 0.0 || entry[1] < entry[0]) ? 1 : 0;
    if (entry[1 - near] >= 0.0) stack[top++] = children[1 - near];
    if (entry[near] >= 0.0) stack[top++] = children[near];
  }
  if (best_id == ~0u) return std::nullopt;
  return make_ray_hit(best_id, best_t, q.o, q.d);
}

std::optional<RayHit> CollisionWorld::raycast_brute_force(const glm::vec3& origin, const glm::vec3& direction,
                                                          float max_distance) const {
  require_built();
  RayQuery q;
  if (!make_ray(origin, direction, max_distance, q)) return std::nullopt;
  double best_t = q.t_max;
  uint32_t best_id = ~0u;
  for (uint32_t id = 0; id < triangle_count(); ++id) {
    const glm::vec3* v = &triangles_[3 * std::size_t{id}];
    double t;
    if (ray_triangle(q.o, q.d, d3(v[0]), d3(v[1]), d3(v[2]), t) && t >= 0.0 && closer(t, id, best_t, best_id)) {
      best_t = t;
      best_id = id;
    }
  }
  if (best_id == ~0u) return std::nullopt;
  return make_ray_hit(best_id, best_t, q.o, q.d);
}

// Depth first, second child pushed before the first, so the first child's subtree is visited
// first: the same order for every query.
template <class F>
bool CollisionWorld::visit_box(const glm::vec3& lo, const glm::vec3& hi, F&& f) const {
  uint32_t stack[kStackSize];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (glm::any(glm::lessThan(node.max, lo)) || glm::any(glm::greaterThan(node.min, hi))) continue;
    if (node.count > 0) {
      for (uint32_t i = node.first; i < node.first + node.count; ++i)
        if (f(leaf_triangles_[i])) return true;
      continue;
    }
    stack[top++] = node.first;
    stack[top++] = static_cast<uint32_t>(&node - nodes_.data()) + 1;
  }
  return false;
}

bool CollisionWorld::overlap_sphere(const glm::vec3& center, float radius) const {
  return overlap_capsule({center, center, radius});
}

bool CollisionWorld::overlap_capsule(const Capsule& capsule) const {
  require_built();
  if (nodes_.empty() || !valid_capsule(capsule)) return false;
  const dvec3 p = d3(capsule.a), q = d3(capsule.b);
  const double r = capsule.radius, r2 = r * r;
  const glm::vec3 lo = glm::min(capsule.a, capsule.b) - capsule.radius;
  const glm::vec3 hi = glm::max(capsule.a, capsule.b) + capsule.radius;
  return visit_box(lo, hi, [&](const LeafTriangle& t) {
    return closest_segment_triangle(p, q, d3(t.v0), d3(t.v1), d3(t.v2)).dist2 < r2;
  });
}

std::size_t CollisionWorld::capsule_contacts(const Capsule& capsule, float margin, std::vector<Contact>& out) const {
  require_built();
  out.clear();
  if (nodes_.empty() || !valid_capsule(capsule) || !std::isfinite(margin) || margin < 0.0f ||
      margin > kMaxCoordinate)
    return 0;
  const dvec3 p = d3(capsule.a), q = d3(capsule.b);
  const double reach = double{capsule.radius} + margin;
  const glm::vec3 lo = glm::min(capsule.a, capsule.b) - (capsule.radius + margin);
  const glm::vec3 hi = glm::max(capsule.a, capsule.b) + (capsule.radius + margin);
  visit_box(lo, hi, [&](const LeafTriangle& t) {
    const dvec3 a = d3(t.v0), b = d3(t.v1), c = d3(t.v2);
    const Closest cl = closest_segment_triangle(p, q, a, b, c);
    if (!(cl.dist2 < reach * reach)) return false;
    const double dist = std::sqrt(cl.dist2);
    Contact contact;
    contact.triangle = t.id;
    contact.instance = triangle_instance_[t.id];
    contact.user_id = instance_user_ids_[contact.instance];
    contact.point = glm::vec3(cl.on_triangle);
    contact.normal = glm::vec3(separating_normal(cl, dist, p, q, a, b, c));
    contact.depth = static_cast<float>(capsule.radius - dist);
    out.push_back(contact);
    return false;
  });
  std::sort(out.begin(), out.end(), [](const Contact& x, const Contact& y) { return x.triangle < y.triangle; });
  return out.size();
}

namespace {

struct SweepQuery {
  dvec3 p, q, motion, inv;
  double radius, max_gap;
  dvec3 center, extent;  // the capsule's box, as a point moving along `motion` against inflated boxes
};

// The public hit of the closest sweep result `r` (triangle `id`): times rounded down, so a
// float position computed from them never overlaps.
SweepHit sweep_hit(uint32_t id, uint32_t instance, uint64_t user_id, const SweepResult& r, const SweepQuery& s) {
  SweepHit hit;
  hit.triangle = id;
  hit.instance = instance;
  hit.user_id = user_id;
  hit.time = round_down(r.time);
  hit.distance = round_down(r.time * glm::length(s.motion));
  hit.point = glm::vec3(r.point);
  hit.normal = glm::vec3(r.normal);
  hit.started_overlapping = r.started_overlapping;
  return hit;
}

bool make_sweep(const Capsule& capsule, const glm::vec3& motion, SweepQuery& s) {
  if (!valid_capsule(capsule) || !finite_in_range(motion)) return false;
  s.motion = d3(motion);
  if (!(glm::dot(s.motion, s.motion) > 0.0)) return false;
  if (!finite_in_range(capsule.a + motion) || !finite_in_range(capsule.b + motion)) return false;
  s.p = d3(capsule.a);
  s.q = d3(capsule.b);
  s.radius = capsule.radius;
  s.max_gap = sweep_max_gap(s.p, s.q, s.motion);
  const dvec3 lo = glm::min(s.p, s.q) - s.radius, hi = glm::max(s.p, s.q) + s.radius;
  s.center = (lo + hi) * 0.5;
  s.extent = (hi - lo) * 0.5 + (s.max_gap + 1e-4);
  s.inv = slab_inverse(s.motion);
  return true;
}

bool sweep_one(const SweepQuery& s, const dvec3& a, const dvec3& b, const dvec3& c, double t_limit, SweepResult& r) {
  return sweep_triangle(s.p, s.q, s.radius, CollisionWorld::sweep_tolerance(), s.max_gap, s.motion, a, b, c, t_limit,
                        r);
}

}  // namespace

std::optional<SweepHit> CollisionWorld::sweep_capsule(const Capsule& capsule, const glm::vec3& motion) const {
  require_built();
  SweepQuery s;
  if (nodes_.empty() || !make_sweep(capsule, motion, s)) return std::nullopt;
  double best_t = 1.0;
  uint32_t best_id = ~0u;
  SweepResult best{};
  auto box_entry = [&](const glm::vec3& lo, const glm::vec3& hi, double t_max) {
    return ray_box(s.center, s.inv, d3(lo) - s.extent, d3(hi) + s.extent, t_max);
  };
  uint32_t stack[kStackSize];
  int top = 0;
  if (box_entry(nodes_[0].min, nodes_[0].max, best_t) < 0.0) return std::nullopt;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (node.count > 0) {
      for (uint32_t i = node.first; i < node.first + node.count; ++i) {
        const LeafTriangle& tri = leaf_triangles_[i];
        const Bounds3 tb = triangle_bounds(&tri.v0);
        if (box_entry(tb.lo, tb.hi, best_t) < 0.0) continue;
        SweepResult r;
        if (sweep_one(s, d3(tri.v0), d3(tri.v1), d3(tri.v2), best_t, r) &&
            closer(r.time, tri.id, best_t, best_id)) {
          best = r;
          best_t = r.time;
          best_id = tri.id;
        }
      }
      continue;
    }
    const uint32_t children[2] = {static_cast<uint32_t>(&node - nodes_.data()) + 1, node.first};
    double entry[2];
    for (int k = 0; k < 2; ++k) entry[k] = box_entry(nodes_[children[k]].min, nodes_[children[k]].max, best_t);
    const int near = entry[1] >= 0.0 && (entry[0] < 0.0 || entry[1] < entry[0]) ? 1 : 0;
    if (entry[1 - near] >= 0.0) stack[top++] = children[1 - near];
    if (entry[near] >= 0.0) stack[top++] = children[near];
  }
  if (best_id == ~0u) return std::nullopt;
  const uint32_t instance = triangle_instance_[best_id];
  return sweep_hit(best_id, instance, instance_user_ids_[instance], best, s);
}

std::optional<SweepHit> CollisionWorld::sweep_capsule_brute_force(const Capsule& capsule,
                                                                  const glm::vec3& motion) const {
  require_built();
  SweepQuery s;
  if (!make_sweep(capsule, motion, s)) return std::nullopt;
  double best_t = 1.0;
  uint32_t best_id = ~0u;
  SweepResult best{};
  for (uint32_t id = 0; id < triangle_count(); ++id) {
    const glm::vec3* v = &triangles_[3 * std::size_t{id}];
    SweepResult r;
    if (sweep_one(s, d3(v[0]), d3(v[1]), d3(v[2]), best_t, r) &&
        closer(r.time, id, best_t, best_id)) {
      best = r;
      best_t = r.time;
      best_id = id;
    }
  }
  if (best_id == ~0u) return std::nullopt;
  const uint32_t instance = triangle_instance_[best_id];
  return sweep_hit(best_id, instance, instance_user_ids_[instance], best, s);
}

}  // namespace halogen::gameplay
