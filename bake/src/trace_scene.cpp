// See trace_scene.h.
#include "halogen/bake/trace_scene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <mutex>

#include "halogen/bake/error.h"
#include "halogen/render/draw_tree.h"

namespace halogen::bake {
namespace {

bool finite(const glm::mat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) return false;
  return true;
}

// One DrawPart in world space: what the filters and hit_point() read back.
struct PartData {
  const render::SceneAsset* asset = nullptr;
  const render::MaterialAsset* material = nullptr;
  bool double_sided = false;
  float winding = 1.0f;  // -1: a mirroring matrix, whose outward faces wind clockwise in world space
  glm::mat4 world{1.0f};
  glm::mat3 normal_matrix{1.0f};
  const render::Vertex* vertices = nullptr;  // the primitive's vertex 0 (scene or skinned)
  const render::PrimitiveAsset* primitive = nullptr;
  std::vector<uint32_t> indices;             // 3 per triangle, relative to `vertices`
  std::vector<float> positions;              // world xyz per vertex, + 1 float of Embree padding

  glm::vec3 position(uint32_t v) const { return {positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]}; }
  // The face's normal pointing out of its front side (counter-clockwise in object space).
  glm::vec3 front_normal(uint32_t triangle) const {
    const glm::vec3 p0 = position(indices[3 * triangle]), p1 = position(indices[3 * triangle + 1]),
                    p2 = position(indices[3 * triangle + 2]);
    return winding * glm::cross(p1 - p0, p2 - p0);
  }
  glm::vec2 uv(uint32_t triangle, float u, float v) const {
    const uint32_t* t = &indices[3 * triangle];
    return (1.0f - u - v) * vertices[t[0]].uv + u * vertices[t[1]].uv + v * vertices[t[2]].uv;
  }
};

// What one transparent surface lets through where a ray crosses it: (1 - opacity) x tint, the
// opacity being the base colour's alpha (texture included) and the tint its colour.
glm::vec3 pane_transmission(const PartData& part, uint32_t triangle, float u, float v) {
  const render::MaterialAsset& m = *part.material;
  const glm::vec4 base = m.base_color * sample_texture(*part.asset, m.base_color_texture, part.uv(triangle, u, v), glm::vec4(1.0f));
  const float opacity = std::clamp(base.a, 0.0f, 1.0f);
  return (1.0f - opacity) * glm::clamp(glm::vec3(base), glm::vec3(0.0f), glm::vec3(1.0f));
}

// The transparent surfaces one transmittance query has crossed, so that a surface Embree
// reports twice (a triangle referenced from two BVH leaves, or a ray through the edge two
// triangles of one face share) attenuates once.
constexpr uint32_t kMaxPanes = 16;

// Embree's context, extended with what the filters need to know about the ray.
struct Context {
  RTCIntersectContext base;
  bool camera = false;
  // Occlusion queries: transparent surfaces multiply `transmittance` instead of stopping the ray.
  glm::vec3 transmittance{1.0f};
  uint32_t panes = 0;
  std::array<std::pair<uint32_t, float>, kMaxPanes> crossed{};  // (part, t)
};

void intersect_filter(const RTCFilterFunctionNArguments* args) {
  const auto* part = static_cast<const PartData*>(args->geometryUserPtr);
  const bool camera = reinterpret_cast<const Context*>(args->context)->camera;
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const uint32_t triangle = RTCHitN_primID(args->hit, args->N, i);
    if (camera && !part->double_sided) {
      const glm::vec3 dir(RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i),
                          RTCRayN_dir_z(args->ray, args->N, i));
      if (glm::dot(part->front_normal(triangle), dir) >= 0.0f) {  // a back face: culled
        args->valid[i] = 0;
        continue;
      }
    }
    if (part->material->alpha_mask &&
        alpha_cut(*part->asset, *part->material,
                  part->uv(triangle, RTCHitN_u(args->hit, args->N, i), RTCHitN_v(args->hit, args->N, i))))
      args->valid[i] = 0;
  }
}

// Shadow rays: an alpha mask's cut-away texels let the ray pass; a transparent (alpha-blended)
// surface lets it pass attenuated by its transmission, on the faces the forward pass draws
// (both for a double-sided material, else the front: a single-sided pane seen from behind is
// not there for the rasteriser either). A ray through more than kMaxPanes of them, or whose
// transmittance reaches zero, is stopped.
void occluded_filter(const RTCFilterFunctionNArguments* args) {
  const auto* part = static_cast<const PartData*>(args->geometryUserPtr);
  auto* context = reinterpret_cast<Context*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const uint32_t triangle = RTCHitN_primID(args->hit, args->N, i);
    const float u = RTCHitN_u(args->hit, args->N, i), v = RTCHitN_v(args->hit, args->N, i);
    if (alpha_cut(*part->asset, *part->material, part->uv(triangle, u, v))) {
      args->valid[i] = 0;
      continue;
    }
    if (!part->material->alpha_blend) continue;
    const glm::vec3 dir(RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i),
                        RTCRayN_dir_z(args->ray, args->N, i));
    args->valid[i] = 0;  // passes, unless it stops the ray below
    if (!part->double_sided && glm::dot(part->front_normal(triangle), dir) >= 0.0f) continue;  // not drawn
    const uint32_t id = RTCHitN_geomID(args->hit, args->N, i);
    const float t = RTCRayN_tfar(args->ray, args->N, i);
    bool seen = false;
    for (uint32_t k = 0; k < context->panes; ++k)
      seen = seen || (context->crossed[k].first == id && std::abs(context->crossed[k].second - t) <= 1e-4f * std::max(t, 1.0f));
    if (seen) continue;
    if (context->panes == kMaxPanes) {
      args->valid[i] = -1;
      continue;
    }
    context->crossed[context->panes++] = {id, t};
    context->transmittance *= pane_transmission(*part, triangle, u, v);
    if (std::max({context->transmittance.r, context->transmittance.g, context->transmittance.b}) <= 0.0f) args->valid[i] = -1;
  }
}

RTCRay to_embree(const Ray& ray) {
  RTCRay r{};
  r.org_x = ray.origin.x;
  r.org_y = ray.origin.y;
  r.org_z = ray.origin.z;
  r.dir_x = ray.direction.x;
  r.dir_y = ray.direction.y;
  r.dir_z = ray.direction.z;
  r.tnear = ray.tnear;
  r.tfar = ray.tfar;
  r.mask = ~0u;
  r.flags = 0;
  r.time = 0.0f;
  return r;
}

}  // namespace

struct TraceScene::Impl {
  const render::SceneAsset* asset = nullptr;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<std::unique_ptr<PartData>> parts;  // by Embree geometry id; null: left out
  uint64_t triangles = 0;
  std::vector<std::string> warnings;
  std::mutex error_mutex;
  std::string embree_error;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  void check(const char* what) {
    std::lock_guard lock(error_mutex);
    if (!embree_error.empty()) throw Error(std::string("Embree: ") + what + ": " + embree_error);
  }
};

TraceScene::TraceScene(const render::SceneAsset& asset, std::span<const render::DrawPart> parts,
                       std::span<const render::Vertex> skinned_vertices)
    : impl_(std::make_unique<Impl>()) {
  Impl& im = *impl_;
  im.asset = &asset;
  im.device = rtcNewDevice("threads=1");
  if (!im.device) throw Error("Embree: cannot create a device (error " + std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
  rtcSetDeviceErrorFunction(
      im.device,
      [](void* user, RTCError code, const char* message) {
        auto* self = static_cast<Impl*>(user);
        std::lock_guard lock(self->error_mutex);
        if (self->embree_error.empty()) self->embree_error = std::to_string(int(code)) + " " + (message ? message : "");
      },
      &im);
  im.scene = rtcNewScene(im.device);
  // Robust traversal: no ray slips between two triangles sharing an edge (no light leaks).
  rtcSetSceneFlags(im.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(im.scene, RTC_BUILD_QUALITY_HIGH);

  std::vector<const render::PrimitiveAsset*> primitives;  // GpuScene order
  for (const render::MeshAsset& mesh : asset.meshes)
    for (const render::PrimitiveAsset& p : mesh.primitives) primitives.push_back(&p);

  im.parts.resize(parts.size());
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const render::DrawPart& part = parts[i];
    const std::string name = "draw part " + std::to_string(i);
    if (part.primitive >= primitives.size())
      throw Error(name + ": primitive " + std::to_string(part.primitive) + " of " + std::to_string(primitives.size()));
    if (part.material >= asset.materials.size())
      throw Error(name + ": material " + std::to_string(part.material) + " of " + std::to_string(asset.materials.size()));
    const render::PrimitiveAsset& prim = *primitives[part.primitive];
    if (uint64_t(prim.first_index) + prim.index_count > asset.indices.size() || prim.index_count % 3 != 0)
      throw Error(name + ": primitive " + std::to_string(part.primitive) + "'s indices lie outside the asset's " +
                  std::to_string(asset.indices.size()) + " or are not whole triangles");
    const render::Vertex* vertices = nullptr;
    if (part.skinned_vertex_offset >= 0) {
      if (uint64_t(part.skinned_vertex_offset) + prim.vertex_count > skinned_vertices.size())
        throw Error(name + ": skinned vertices [" + std::to_string(part.skinned_vertex_offset) + ", +" +
                    std::to_string(prim.vertex_count) + ") beyond the frame's " + std::to_string(skinned_vertices.size()));
      vertices = skinned_vertices.data() + part.skinned_vertex_offset;
    } else {
      if (prim.vertex_offset < 0 || uint64_t(prim.vertex_offset) + prim.vertex_count > asset.vertices.size())
        throw Error(name + ": primitive " + std::to_string(part.primitive) + "'s vertices lie outside the asset's " +
                    std::to_string(asset.vertices.size()));
      vertices = asset.vertices.data() + prim.vertex_offset;
    }
    if (!finite(part.world)) {
      im.warnings.push_back(name + " has a non-finite world matrix; it is left out of the traced scene");
      continue;
    }
    auto data = std::make_unique<PartData>();
    data->asset = &asset;
    data->material = &asset.materials[part.material];
    data->double_sided = (part.flags & render::kDrawDoubleSided) != 0;  // the geometry pass reads the flag
    data->world = part.world;
    data->normal_matrix = glm::transpose(glm::inverse(glm::mat3(part.world)));
    data->winding = glm::determinant(glm::mat3(part.world)) < 0.0f ? -1.0f : 1.0f;
    data->vertices = vertices;
    data->primitive = &prim;
    data->indices.assign(asset.indices.begin() + prim.first_index, asset.indices.begin() + prim.first_index + prim.index_count);
    for (uint32_t index : data->indices)
      if (index >= prim.vertex_count)
        throw Error(name + ": primitive " + std::to_string(part.primitive) + " has index " + std::to_string(index) +
                    " beyond its " + std::to_string(prim.vertex_count) + " vertices");
    data->positions.resize(std::size_t(prim.vertex_count) * 3 + 1, 0.0f);
    for (uint32_t v = 0; v < prim.vertex_count; ++v) {
      const glm::vec3 p = glm::vec3(part.world * glm::vec4(vertices[v].position, 1.0f));
      data->positions[3 * v] = p.x;
      data->positions[3 * v + 1] = p.y;
      data->positions[3 * v + 2] = p.z;
    }
    const auto triangles = static_cast<uint32_t>(data->indices.size() / 3);
    if (triangles == 0 || prim.vertex_count == 0) continue;
    RTCGeometry geom = rtcNewGeometry(im.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, data->positions.data(), 0,
                               3 * sizeof(float), prim.vertex_count);
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, data->indices.data(), 0,
                               3 * sizeof(uint32_t), triangles);
    rtcSetGeometryUserData(geom, data.get());
    if (!data->double_sided || data->material->alpha_mask) rtcSetGeometryIntersectFilterFunction(geom, intersect_filter);
    if (data->material->alpha_mask || data->material->alpha_blend) rtcSetGeometryOccludedFilterFunction(geom, occluded_filter);
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(im.scene, geom, static_cast<unsigned>(i));
    rtcReleaseGeometry(geom);
    im.triangles += triangles;
    im.parts[i] = std::move(data);
  }
  rtcCommitScene(im.scene);
  im.check("building the scene");
}

TraceScene::~TraceScene() = default;
TraceScene::TraceScene(TraceScene&&) noexcept = default;
TraceScene& TraceScene::operator=(TraceScene&&) noexcept = default;

TraceScene TraceScene::of_frame(const render::SceneAsset& asset, const render::FrameDescription& frame) {
  return TraceScene(asset, frame.opaque, frame.skinned_vertices);
}

std::vector<render::DrawPart> TraceScene::instance_parts(const render::SceneAsset& asset, std::vector<uint32_t>* instance_of_part) {
  const std::vector<uint32_t> first = render::primitive_offsets(asset);  // GpuScene order
  std::vector<render::DrawPart> out;
  if (instance_of_part) instance_of_part->clear();
  for (uint32_t i = 0; i < asset.instances.size(); ++i) {
    const render::InstanceAsset& inst = asset.instances[i];
    if (inst.skin >= 0 || inst.mesh >= asset.meshes.size()) continue;  // baking traces static, rigid geometry
    const render::MeshAsset& mesh = asset.meshes[inst.mesh];
    for (uint32_t p = 0; p < mesh.primitives.size(); ++p) {
      render::DrawPart part;
      part.primitive = first[inst.mesh] + p;
      part.material = mesh.primitives[p].material;
      part.flags = render::kDrawShadowCaster;
      if (part.material < asset.materials.size() && asset.materials[part.material].double_sided)
        part.flags |= render::kDrawDoubleSided;
      if (part.material < asset.materials.size() && asset.materials[part.material].alpha_mask)
        part.flags |= render::kDrawAlphaMask;
      part.world = part.prev_world = inst.world;
      out.push_back(part);
      if (instance_of_part) instance_of_part->push_back(i);
    }
  }
  return out;
}

std::optional<TraceHit> TraceScene::intersect(const Ray& ray, bool camera) const {
  Context context;
  rtcInitIntersectContext(&context.base);
  context.camera = camera;
  RTCRayHit rh{};
  rh.ray = to_embree(ray);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context.base, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  TraceHit hit;
  hit.t = rh.ray.tfar;
  hit.part = rh.hit.geomID;
  hit.triangle = rh.hit.primID;
  hit.barycentric = {rh.hit.u, rh.hit.v};
  return hit;
}

bool TraceScene::occluded(const Ray& ray) const { return transmittance(ray) == glm::vec3(0.0f); }

glm::vec3 TraceScene::transmittance(const Ray& ray) const {
  Context context;
  rtcInitIntersectContext(&context.base);
  RTCRay r = to_embree(ray);
  rtcOccluded1(impl_->scene, &context.base, &r);
  return r.tfar < 0.0f ? glm::vec3(0.0f) : context.transmittance;  // Embree sets tfar to -inf on a hit
}

bool TraceScene::transparent(std::size_t part) const {
  const auto& p = impl_->parts.at(part);
  return p && p->material->alpha_blend;
}

glm::vec3 TraceScene::transmission(const TraceHit& hit, const glm::vec3& ray_direction) const {
  const PartData& part = *impl_->parts.at(hit.part);
  if (!part.material->alpha_blend) return glm::vec3(0.0f);
  if (!part.double_sided && glm::dot(part.front_normal(hit.triangle), ray_direction) >= 0.0f) return glm::vec3(1.0f);
  return pane_transmission(part, hit.triangle, hit.barycentric.x, hit.barycentric.y);
}

HitPoint TraceScene::hit_point(const TraceHit& hit, const glm::vec3& ray_direction) const {
  const PartData& part = *impl_->parts.at(hit.part);
  const uint32_t* t = &part.indices[3 * hit.triangle];
  const float u = hit.barycentric.x, v = hit.barycentric.y, w = 1.0f - u - v;
  const render::Vertex &a = part.vertices[t[0]], &b = part.vertices[t[1]], &c = part.vertices[t[2]];
  HitPoint h;
  h.material = part.material;
  h.position = w * part.position(t[0]) + u * part.position(t[1]) + v * part.position(t[2]);
  const glm::vec3 front = part.front_normal(hit.triangle);
  const bool front_facing = glm::dot(front, ray_direction) < 0.0f;
  const float len = glm::length(front);
  const glm::vec3 ng = len > 0.0f ? front / len : -glm::normalize(ray_direction);
  h.geometric_normal = front_facing ? ng : -ng;
  h.inputs.front_facing = front_facing;
  h.inputs.normal = part.normal_matrix * (w * a.normal + u * b.normal + v * c.normal);
  const glm::vec4 tangent = w * a.tangent + u * b.tangent + v * c.tangent;
  h.inputs.tangent = glm::vec4(glm::mat3(part.world) * glm::vec3(tangent), tangent.w);
  h.inputs.uv = w * a.uv + u * b.uv + v * c.uv;
  h.inputs.to_eye = -glm::normalize(ray_direction);
  return h;
}

glm::vec3 TraceScene::offset_origin(const glm::vec3& p, const glm::vec3& n) {
  // Wächter and Binder, "A Fast and Robust Method for Avoiding Self-Intersection" (Ray Tracing
  // Gems, 2019): a fixed number of float steps away from the surface, so the offset follows
  // the precision the coordinates have, plus a small absolute one near the origin.
  constexpr float kOrigin = 1.0f / 32.0f, kFloatScale = 1.0f / 65536.0f, kIntScale = 256.0f;
  glm::vec3 out;
  for (int i = 0; i < 3; ++i) {
    const auto steps = static_cast<int32_t>(kIntScale * n[i]);
    const int32_t bits = std::bit_cast<int32_t>(p[i]) + (p[i] < 0.0f ? -steps : steps);
    out[i] = std::abs(p[i]) < kOrigin ? p[i] + kFloatScale * n[i] : std::bit_cast<float>(bits);
  }
  return out;
}

uint32_t TraceScene::part_triangles(std::size_t part) const {
  const auto& p = impl_->parts.at(part);
  return p ? static_cast<uint32_t>(p->indices.size() / 3) : 0;
}

std::array<glm::vec3, 3> TraceScene::triangle_positions(std::size_t part, uint32_t triangle) const {
  const PartData& p = *impl_->parts.at(part);
  const uint32_t* t = &p.indices.at(3 * std::size_t(triangle));
  return {p.position(t[0]), p.position(t[1]), p.position(t[2])};
}

std::array<uint32_t, 3> TraceScene::triangle_indices(std::size_t part, uint32_t triangle) const {
  const PartData& p = *impl_->parts.at(part);
  const uint32_t* t = &p.indices.at(3 * std::size_t(triangle));
  return {t[0], t[1], t[2]};
}

const std::vector<glm::vec2>* TraceScene::lightmap_uvs(std::size_t part) const {
  const auto& p = impl_->parts.at(part);
  return p && !p->primitive->uv1.empty() && p->primitive->uv1.size() == p->primitive->vertex_count ? &p->primitive->uv1 : nullptr;
}

const render::SceneAsset& TraceScene::asset() const { return *impl_->asset; }
std::size_t TraceScene::part_count() const { return impl_->parts.size(); }
uint64_t TraceScene::triangle_count() const { return impl_->triangles; }
const std::vector<std::string>& TraceScene::warnings() const { return impl_->warnings; }

}  // namespace halogen::bake
