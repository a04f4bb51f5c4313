// See state_hash.h.
#include "halogen/sandbox/state_hash.h"

#include <algorithm>
#include <bit>
#include <numeric>

#include <xxhash.h>

#include "halogen/gameplay/components.h"
#include "halogen/gameplay/particles.h"
#include "halogen/gameplay/path_follower.h"
#include "halogen/scripts/script_component.h"

namespace halogen::sandbox {
namespace {

// Gathers fields as fixed-width little-endian bits, then hashes them in one XXH3-64 call (a
// streaming update per 4-byte field cost more than the simulation tick itself).
class Hasher {
 public:
  Hasher() { bytes_.reserve(4096); }
  uint64_t digest() const { return XXH3_64bits(bytes_.data(), bytes_.size()); }

  void bytes(const void* p, std::size_t n) { bytes_.append(static_cast<const char*>(p), n); }
  void u32(uint32_t v) { bytes(&v, sizeof v); }
  void u64(uint64_t v) { bytes(&v, sizeof v); }
  void boolean(bool v) { u32(v ? 1u : 0u); }
  void f32(float v) { u32(std::bit_cast<uint32_t>(v)); }
  void f64(double v) { u64(std::bit_cast<uint64_t>(v)); }
  void vec(const glm::vec2& v) { f32(v.x), f32(v.y); }
  void vec(const glm::vec3& v) { f32(v.x), f32(v.y), f32(v.z); }
  void vec(const glm::vec4& v) { f32(v.x), f32(v.y), f32(v.z), f32(v.w); }
  void quat(const glm::quat& q) { f32(q.x), f32(q.y), f32(q.z), f32(q.w); }
  void vec(const glm::dvec3& v) { f64(v.x), f64(v.y), f64(v.z); }
  void vec(const glm::dvec4& v) { f64(v.x), f64(v.y), f64(v.z), f64(v.w); }
  void mat(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c) vec(m[c]);
  }
  void mat(const glm::dmat4& m) {
    for (int c = 0; c < 4; ++c) vec(m[c]);
  }
  void str(const std::string& s) {
    u64(s.size());
    bytes(s.data(), s.size());
  }
  void entity(ecs::Entity e) { u32(e.index), u32(e.generation); }

 private:
  std::string bytes_;
};

// Every component of type T in entity order, each as (entity, fields).
template <class T, class Fields>
uint64_t hash_pool(const ecs::Registry& registry, Fields fields) {
  Hasher h;
  const ecs::Pool<T>* pool = registry.find_pool<T>();
  if (!pool) return h.digest();
  const std::span<const ecs::Entity> entities = pool->entities();
  const std::span<const T> data = pool->data();
  std::vector<uint32_t> order(entities.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return entities[a] < entities[b]; });
  h.u64(order.size());
  for (uint32_t i : order) {
    h.entity(entities[i]);
    fields(h, data[i]);
  }
  return h.digest();
}

void local_light(Hasher& h, const render::LocalLight& l) {
  h.u32(static_cast<uint32_t>(l.type));
  h.vec(l.position), h.f32(l.radius), h.vec(l.color), h.f32(l.intensity), h.vec(l.direction);
  h.f32(l.inner_angle), h.f32(l.outer_angle), h.f32(l.min_marked_angular_size);
  h.boolean(l.cast_shadows), h.f32(l.shadow_fade_start), h.f32(l.shadow_off_size);
}

void sun(Hasher& h, const render::DirectionalLight& s) {
  h.vec(s.direction), h.vec(s.color), h.f32(s.intensity), h.boolean(s.cast_shadows);
  h.u32(s.cascades.count), h.f32(s.cascades.shadow_distance), h.f32(s.cascades.split_lambda);
  for (float split : s.cascades.splits) h.f32(split);
  h.boolean(s.cascades.stabilize);
}

}  // namespace

const char* state_part_name(StatePart part) {
  switch (part) {
    case StatePart::entities: return "entities";
    case StatePart::player: return "player";
    case StatePart::transform: return "Transform";
    case StatePart::world_transform: return "WorldTransform";
    case StatePart::light: return "LightComponent";
    case StatePart::sun: return "SunComponent";
    case StatePart::decal: return "DecalComponent";
    case StatePart::path_follower: return "PathFollower";
    case StatePart::animator: return "Animator";
    case StatePart::skinned_pose: return "SkinnedMesh";
    case StatePart::mesh_renderer: return "MeshRenderer";
    case StatePart::script: return "ScriptComponent";
    case StatePart::particles: return "ParticleEmitterComponent";
    case StatePart::parent: return "Parent";
    case StatePart::count: break;
  }
  return "?";
}

StateHash hash_state(const ecs::Registry& r, const gameplay::PlayerState& p) {
  using namespace gameplay;
  std::array<uint64_t, kStatePartCount> parts{};
  auto set = [&](StatePart part, uint64_t v) { parts[static_cast<std::size_t>(part)] = v; };
  {
    Hasher h;
    const ecs::EntityAllocator& a = r.entity_allocator();
    h.u64(a.slot_table().size());
    h.bytes(a.slot_table().data(), a.slot_table().size_bytes());
    h.u64(a.free_list().size());
    h.bytes(a.free_list().data(), a.free_list().size_bytes());
    set(StatePart::entities, h.digest());
  }
  {
    Hasher h;
    h.vec(p.position), h.vec(p.velocity), h.f32(p.yaw), h.f32(p.pitch), h.f32(p.eye_height);
    h.vec(p.ground_normal), h.f32(p.fire_cooldown);
    h.boolean(p.grounded), h.boolean(p.crouched), h.boolean(p.flashlight_on);
    h.boolean(p.use_held), h.boolean(p.flashlight_held), h.u32(p.teleports), h.u64(p.tick);
    set(StatePart::player, h.digest());
  }
  set(StatePart::transform, hash_pool<Transform>(r, [](Hasher& h, const Transform& t) {
        h.vec(t.position), h.quat(t.rotation), h.vec(t.scale);
      }));
  set(StatePart::world_transform, hash_pool<WorldTransform>(r, [](Hasher& h, const WorldTransform& w) {
        h.mat(w.world), h.mat(w.prev_world), h.u32(w.moved_tick);
      }));
  set(StatePart::light, hash_pool<LightComponent>(r, [](Hasher& h, const LightComponent& l) {
        local_light(h, l.light), h.boolean(l.enabled);
      }));
  set(StatePart::sun, hash_pool<SunComponent>(r, [](Hasher& h, const SunComponent& s) {
        sun(h, s.sun), h.boolean(s.enabled);
      }));
  set(StatePart::decal, hash_pool<DecalComponent>(r, [](Hasher& h, const DecalComponent& d) {
        h.vec(d.normal), h.vec(d.size), h.f32(d.depth), h.u32(d.material), h.f32(d.lifetime), h.f32(d.age);
      }));
  set(StatePart::path_follower, hash_pool<PathFollower>(r, [](Hasher& h, const PathFollower& f) {
        h.u64(f.points.size());
        for (const glm::vec3& q : f.points) h.vec(q);
        h.f32(f.speed), h.boolean(f.loop), h.mat(f.local), h.f32(f.distance);
      }));
  set(StatePart::animator, hash_pool<Animator>(r, [](Hasher& h, const Animator& a) {
        h.u32(a.clip), h.u64(std::bit_cast<uint64_t>(a.time)), h.f32(a.speed), h.boolean(a.loop), h.boolean(a.playing);
      }));
  set(StatePart::skinned_pose, hash_pool<SkinnedMesh>(r, [](Hasher& h, const SkinnedMesh& s) {
        h.u32(s.model), h.u32(s.skinned_frames);
        h.u64(s.palette.size());
        for (const glm::mat4& m : s.palette) h.mat(m);
        h.u64(s.vertices.size());
        for (const render::Vertex& v : s.vertices) h.vec(v.position);
      }));
  set(StatePart::mesh_renderer, hash_pool<MeshRenderer>(r, [](Hasher& h, const MeshRenderer& m) {
        h.u32(m.draw_tree), h.boolean(m.receives_decals);
      }));
  set(StatePart::script, hash_pool<scripts::ScriptComponent>(r, [](Hasher& h, const scripts::ScriptComponent& s) {
        h.str(s.path);
        h.u64(s.params.size());
        for (const auto& [key, value] : s.params) h.str(key), h.str(value);  // std::map: sorted
      }));
  set(StatePart::particles, hash_pool<ParticleEmitterComponent>(r, [](Hasher& h, const ParticleEmitterComponent& e) {
        const ParticleEmitterSettings& s = e.settings;
        h.f32(s.rate), h.u32(s.burst), h.f32(s.lifetime), h.f32(s.lifetime_jitter), h.vec(s.velocity), h.f32(s.spread);
        h.f32(s.speed_jitter), h.vec(s.gravity), h.f32(s.drag), h.f32(s.size_start), h.f32(s.size_end);
        h.vec(s.color_start), h.vec(s.color_end), h.u32(uint32_t(s.blend)), h.u32(uint32_t(s.sprite));
        h.u32(s.sprite_frames), h.boolean(s.lit), h.f32(s.sun_exposure), h.f32(s.softness), h.u32(s.max_particles);
        h.u32(s.seed), h.boolean(s.collide), h.f32(s.bounce), h.f32(s.friction);
        h.boolean(e.emitting), h.boolean(e.started), h.f64(e.pending), h.u64(e.emitted), h.u64(e.dropped);
        h.boolean(e.expires), h.f32(e.step_seconds);
        h.u64(e.particles.size());
        for (const Particle& p : e.particles) h.vec(p.position), h.vec(p.velocity), h.f32(p.age), h.f32(p.lifetime);
      }));
  set(StatePart::parent, hash_pool<Parent>(r, [](Hasher& h, const Parent& p) { h.entity(p.entity); }));

  StateHash out;
  out.total = XXH3_64bits(parts.data(), sizeof parts);
  for (std::size_t i = 0; i < kStatePartCount; ++i) out.parts[i] = static_cast<uint32_t>(parts[i]);
  return out;
}

std::vector<std::string> differing_parts(const StateHash& a, const StateHash& b) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < kStatePartCount; ++i)
    if (a.parts[i] != b.parts[i]) names.push_back(state_part_name(static_cast<StatePart>(i)));
  return names;
}

}  // namespace halogen::sandbox
