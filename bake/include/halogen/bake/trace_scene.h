// TraceScene: static geometry in an Embree 3 scene, the one ray-query structure of the bake
// library. Built from a SceneAsset and DrawParts (a frame's opaque parts for ground truth, the
// asset's rigid instances for baking), each part flattened into world space as one Embree
// triangle geometry (geometry id = part index). Queries are thread-safe and take no lock, so any
// number of jobs trace at once. Camera rays skip the back faces of single-sided parts (the
// geometry pass culls them); every ray skips what an alpha mask cuts away; shadow rays are
// stopped by both faces of opaque parts (the shadow pass draws both) and pass transparent
// (alpha-blended) ones attenuated by their transmission (transmittance()). Used by ground_truth.cpp and the baker.
//
// Bad input: a part naming a primitive, material, index or skinned vertex that does not exist
// throws bake::Error naming the part; a part with a non-finite matrix is left out with a
// warning; triangles with non-finite or coincident vertices are never hit (Embree skips them).
// The BVH build runs on the calling thread only (Embree "threads=1"): no thread pool beside the
// job system's workers, and the same structure whatever the machine.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "halogen/bake/material.h"
#include "halogen/render/frame.h"
#include "halogen/render/scene_asset.h"

namespace halogen::bake {

struct Ray {
  glm::vec3 origin{0.0f};
  glm::vec3 direction{0.0f, 0.0f, -1.0f};  // need not be unit; t is in its units
  float tnear = 0.0f;
  float tfar = std::numeric_limits<float>::infinity();
};

struct TraceHit {
  float t = 0.0f;
  uint32_t part = 0;      // index into the parts the scene was built from
  uint32_t triangle = 0;  // within the part's primitive
  glm::vec2 barycentric{0.0f};  // Embree's u, v: weights of the triangle's 2nd and 3rd vertex
};

// What a hit looks like to shading: world position (from the barycentrics, not origin + t *
// direction, for precision), the unit geometric normal on the side the ray came from (where
// shadow rays start), and the material's inputs.
struct HitPoint {
  glm::vec3 position{0.0f};
  glm::vec3 geometric_normal{0.0f, 1.0f, 0.0f};
  SurfaceInputs inputs;
  const render::MaterialAsset* material = nullptr;
};

class TraceScene {
 public:
  // `asset` (and `skinned_vertices`) must outlive the scene. Part primitives index the asset's
  // primitives in GpuScene order (meshes in order, each mesh's primitives in order).
  TraceScene(const render::SceneAsset& asset, std::span<const render::DrawPart> parts,
             std::span<const render::Vertex> skinned_vertices = {});
  ~TraceScene();
  TraceScene(TraceScene&&) noexcept;
  TraceScene& operator=(TraceScene&&) noexcept;

  // The frame's opaque parts (skinned ones through the frame's skinned vertices).
  static TraceScene of_frame(const render::SceneAsset& asset, const render::FrameDescription& frame);
  // The asset's rigid instances as DrawParts (render::append_asset_draws without the skinned
  // ones), for baking.
  // `instance_of_part`, when given, receives each part's instance index.
  static std::vector<render::DrawPart> instance_parts(const render::SceneAsset& asset,
                                                      std::vector<uint32_t>* instance_of_part = nullptr);

  // Closest accepted hit. `camera`: the ray is a primary one (back faces of single-sided parts
  // are not seen).
  std::optional<TraceHit> intersect(const Ray& ray, bool camera) const;
  // What a shadow ray lets through over (tnear, tfar): zero when an opaque surface stops it,
  // else the product over the transparent (alpha-blended) surfaces it crosses of their
  // transmission, (1 - opacity) x tint (the base colour's alpha and colour, textures
  // included), each surface once, on the faces the forward pass draws (both for a
  // double-sided material, else the front). More than 16 of them stop it.
  glm::vec3 transmittance(const Ray& ray) const;
  // transmittance(ray) == 0.
  bool occluded(const Ray& ray) const;
  // Whether the part's material is transparent (alpha-blended); and what a ray crossing it at
  // `hit` in `ray_direction` keeps (0 for an opaque part, 1 through the back of a single-sided
  // pane), for path rays that go on through it.
  bool transparent(std::size_t part) const;
  glm::vec3 transmission(const TraceHit& hit, const glm::vec3& ray_direction) const;
  HitPoint hit_point(const TraceHit& hit, const glm::vec3& ray_direction) const;

  // A start point for rays leaving `p` on the side of `geometric_normal`: far enough out that
  // the surface under it is not hit again, scaled with the coordinates' magnitude.
  static glm::vec3 offset_origin(const glm::vec3& p, const glm::vec3& geometric_normal);

  // A part's triangles as traced (world space). 0 for a part left out (non-finite matrix).
  uint32_t part_triangles(std::size_t part) const;
  // Triangle `triangle` of `part`: its world positions and the vertex indices (relative to the
  // primitive) they came from, for charts that follow the mesh's shared edges.
  std::array<glm::vec3, 3> triangle_positions(std::size_t part, uint32_t triangle) const;
  std::array<uint32_t, 3> triangle_indices(std::size_t part, uint32_t triangle) const;

  // The part's primitive's TEXCOORD_1 (one per vertex, indexed as triangle_indices), or null
  // when it has none (or the part was left out).
  const std::vector<glm::vec2>* lightmap_uvs(std::size_t part) const;
  const render::SceneAsset& asset() const;
  std::size_t part_count() const;
  uint64_t triangle_count() const;
  const std::vector<std::string>& warnings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace halogen::bake
