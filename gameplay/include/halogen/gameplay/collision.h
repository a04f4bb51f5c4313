// CollisionWorld: the level's static collision geometry, as world-space triangles under a BVH,
// and the queries the simulation asks of it: ray casts (shooting, "use"), sphere and capsule
// overlaps, capsule contacts (depenetration) and capsule sweeps (continuous collision: time of
// impact and contact normal, so fast movement never tunnels). Built by the level from its
// render::SceneAsset (instance by instance, with the entity id of each as user id) and boxes;
// queried by PlayerController (player.h) and by gameplay systems.
//
// Pure CPU and deterministic: the BVH depends only on the triangles in insertion order, the
// narrow phase is plain IEEE double arithmetic (the library compiles without FP contraction),
// ties between equally close hits go to the lowest triangle id, so the same geometry and the
// same query give bit-identical answers on any machine and in any traversal order.
//
// Units: metres, world space (+Y up). Bad input (NaN or infinite values, zero-length
// directions, negative radii, coordinates beyond kMaxCoordinate) is answered "no hit" / "no
// overlap"; it never crashes. Geometry with bad vertices, out-of-range indices or zero area is
// skipped and counted in stats().
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "halogen/render/scene_asset.h"

namespace halogen::gameplay {

// Queries and vertices beyond this distance from the origin (metres) are refused.
inline constexpr float kMaxCoordinate = 1.0e6f;
// The user id of geometry added without one.
inline constexpr uint64_t kNoUserId = ~uint64_t{0};

// A capsule: the points within `radius` of the segment [a, b] (a == b: a sphere).
struct Capsule {
  glm::vec3 a{0.0f};
  glm::vec3 b{0.0f};
  float radius = 0.0f;
};

// What a query touched: the triangle (its id: the order in which it was added, degenerate ones
// not counted), the instance it belongs to (the value add_* returned) and that instance's user id.
struct HitFeature {
  uint32_t triangle = 0;
  uint32_t instance = 0;
  uint64_t user_id = kNoUserId;
};

struct RayHit : HitFeature {
  float distance = 0.0f;   // along the normalised direction, metres
  glm::vec3 point{0.0f};   // origin + distance * direction
  glm::vec3 normal{0.0f};  // unit geometric normal of the triangle, facing the ray's origin
};

struct SweepHit : HitFeature {
  // Fraction of the motion travelled before contact, in [0, 1]. The capsule moved by
  // time * motion keeps a small gap to every triangle (see sweep_tolerance()), so it never
  // overlaps, unless it started overlapping.
  float time = 0.0f;
  float distance = 0.0f;   // time * |motion|, metres
  glm::vec3 point{0.0f};   // the contact point on the triangle
  glm::vec3 normal{0.0f};  // unit, from the triangle towards the capsule's axis
  bool started_overlapping = false;  // time is 0: the capsule overlapped and moved further in
};

// A triangle the capsule is within `radius + margin` of (contacts query).
struct Contact : HitFeature {
  glm::vec3 point{0.0f};   // closest point on the triangle
  glm::vec3 normal{0.0f};  // unit, from the triangle towards the capsule's axis
  float depth = 0.0f;      // radius - distance: > 0 overlapping, <= 0 separated
};

struct CollisionStats {
  uint32_t triangles = 0;         // kept
  uint32_t skipped_degenerate = 0;  // zero area (or nearly: |cross| <= 1e-12 * edge scale)
  uint32_t skipped_invalid = 0;   // non-finite or out-of-range vertices, indices out of range
  uint32_t instances = 0;
  uint32_t bvh_nodes = 0;
  uint32_t bvh_depth = 0;
  uint32_t bvh_max_leaf = 0;      // most triangles in one leaf
};

class CollisionWorld {
 public:
  // Adding geometry. Each call adds one instance and returns its index; user_id is carried into
  // every hit on its triangles (the level passes the entity id, see entity_user_id() in
  // player.h). Geometry added after build() is queried only after the next build().

  // Every primitive of `mesh` transformed by `world`.
  uint32_t add_mesh(const render::SceneAsset& scene, uint32_t mesh, const glm::mat4& world,
                    uint64_t user_id = kNoUserId);
  // The asset's instance `instance` (its mesh, by its world matrix).
  uint32_t add_scene_instance(const render::SceneAsset& scene, uint32_t instance, uint64_t user_id = kNoUserId);
  // Every instance of the asset, each its own collision instance, all with `user_id`.
  // Returns the index of the first (instances() if the asset has none).
  uint32_t add_scene(const render::SceneAsset& scene, uint64_t user_id = kNoUserId);
  // An oriented box: half extents in its local frame, placed by `world` (12 triangles).
  uint32_t add_box(const glm::vec3& half_extents, const glm::mat4& world, uint64_t user_id = kNoUserId);
  // An indexed triangle list (3 indices per triangle) transformed by `world`.
  uint32_t add_triangles(std::span<const glm::vec3> positions, std::span<const uint32_t> indices,
                         const glm::mat4& world, uint64_t user_id = kNoUserId);

  // Builds the BVH (binned SAH, at most kLeafSize triangles per leaf). Queries need it: a query
  // on a world with geometry added since the last build throws std::logic_error.
  void build();
  bool built() const { return built_; }
  static constexpr uint32_t kLeafSize = 4;

  // Closest hit of the ray origin + t * direction, 0 <= t <= max_distance. `direction` need not
  // be unit length; distances are along its normalised form. Both faces of a triangle are hit.
  std::optional<RayHit> raycast(const glm::vec3& origin, const glm::vec3& direction,
                                float max_distance = kMaxCoordinate) const;
  // The same answer without the BVH, every triangle tested (reference for tests).
  std::optional<RayHit> raycast_brute_force(const glm::vec3& origin, const glm::vec3& direction,
                                            float max_distance = kMaxCoordinate) const;

  // True when some triangle is closer than `radius` to the centre / the capsule's segment
  // (touching at exactly the radius is not overlapping).
  bool overlap_sphere(const glm::vec3& center, float radius) const;
  bool overlap_capsule(const Capsule& capsule) const;
  // Every triangle within radius + margin of the capsule's segment, ordered by triangle id.
  // Returns how many were found; `out` is cleared first.
  std::size_t capsule_contacts(const Capsule& capsule, float margin, std::vector<Contact>& out) const;

  // First contact of the capsule moved along `motion`. Triangles the capsule already overlaps
  // are ignored when the motion leads out of them (so an overlapping capsule can escape) and
  // reported with time 0 and started_overlapping when it leads further in.
  std::optional<SweepHit> sweep_capsule(const Capsule& capsule, const glm::vec3& motion) const;
  std::optional<SweepHit> sweep_capsule_brute_force(const Capsule& capsule, const glm::vec3& motion) const;
  // The gap (metres) a sweep leaves to the surface it reports is between g and g + tolerance,
  // g = tolerance + 3e-7 * (the largest coordinate of the capsule there, or the distance
  // travelled): a few float ulps of slack, so positions the caller computes in float from
  // time and motion never overlap.
  static constexpr double sweep_tolerance() { return 1.0e-5; }

  // The triangles, by id (insertion order).
  std::span<const glm::vec3> triangle_vertices(uint32_t triangle) const;
  uint32_t triangle_count() const { return static_cast<uint32_t>(triangle_instance_.size()); }
  uint32_t instances() const { return static_cast<uint32_t>(instance_user_ids_.size()); }
  uint64_t user_id(uint32_t instance) const { return instance_user_ids_.at(instance); }
  const CollisionStats& stats() const { return stats_; }

  // The BVH's content as a 64-bit hash (tests: the same input builds the same tree).
  uint64_t bvh_hash() const;

  struct Node {
    glm::vec3 min;
    uint32_t first;  // leaf: first triangle in leaf order; inner: index of the second child
    glm::vec3 max;
    uint32_t count;  // leaf: triangle count (> 0); inner: 0 (first child at this index + 1)
  };
  struct LeafTriangle {
    glm::vec3 v0, v1, v2;
    uint32_t id;
  };

 private:
  void add_triangle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, uint32_t instance);
  uint32_t build_node(uint32_t first, uint32_t count, uint32_t depth, std::vector<glm::vec3>& centroids,
                      std::vector<uint32_t>& order);
  void require_built() const;
  RayHit make_ray_hit(uint32_t id, double t, const glm::dvec3& o, const glm::dvec3& d) const;
  // Calls f(leaf triangle) for every leaf triangle whose node box overlaps [lo, hi], in a fixed
  // order; f returns true to stop. Returns whether f stopped. Defined in collision.cpp.
  template <class F>
  bool visit_box(const glm::vec3& lo, const glm::vec3& hi, F&& f) const;

  std::vector<glm::vec3> triangles_;          // 3 vertices per triangle, insertion order
  std::vector<uint32_t> triangle_instance_;   // per triangle
  std::vector<uint64_t> instance_user_ids_;   // per instance
  std::vector<Node> nodes_;
  std::vector<LeafTriangle> leaf_triangles_;  // BVH leaf order
  CollisionStats stats_;
  bool built_ = true;  // nothing added since the last build (an empty world is built)
};

}  // namespace halogen::gameplay
