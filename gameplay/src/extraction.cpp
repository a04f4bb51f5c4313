// See extraction.h.
#include "halogen/gameplay/extraction.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#define XXH_STATIC_LINKING_ONLY  // XXH3_state_t on the stack
#include <xxhash.h>

#include "halogen/ecs/view.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/path_follower.h"
#include "halogen/gameplay/skinning.h"
#include "halogen/render/cascades.h"
#include "halogen/render/culling.h"
#include "halogen/render/light_volumes.h"
#include "halogen/render/transparent.h"
#include "halogen/spu_jobs/counter.h"
#include "halogen/spu_jobs/parallel_for.h"

namespace halogen::gameplay {
namespace {

constexpr uint8_t kCulled = 0, kSmall = 1, kDrawn = 2;  // an object's fate in build_display_list

void check(jobs::JobStatus status, const char* step) {
  if (!status.ok()) throw std::runtime_error(std::string("extraction ") + step + " failed: " + status.message);
}

}  // namespace

glm::mat4 decal_box(const glm::vec3& position, const DecalComponent& d) {
  const glm::vec3 n = glm::length(d.normal) > 1e-6f ? glm::normalize(d.normal) : glm::vec3(0, 1, 0);
  const glm::vec3 up = std::abs(n.y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
  const glm::vec3 x = glm::normalize(glm::cross(up, n));
  const glm::vec3 y = glm::cross(n, x);
  glm::mat4 m(1.0f);
  m[0] = glm::vec4(x * d.size.x, 0.0f);
  m[1] = glm::vec4(y * d.size.y, 0.0f);
  m[2] = glm::vec4(n * d.depth, 0.0f);  // local +Z out of the surface: -Z projects into it
  m[3] = glm::vec4(position, 1.0f);
  return m;
}

glm::dmat4 interpolate_ticks(const glm::dmat4& prev, const glm::dmat4& current, double alpha) {
  return prev + (current - prev) * alpha;
}

glm::mat4 relative_to(const glm::dmat4& world, const glm::dvec3& origin) {
  return glm::mat4(glm::vec4(world[0]), glm::vec4(world[1]), glm::vec4(world[2]),
                   glm::vec4(glm::vec3(glm::dvec3(world[3]) - origin), float(world[3].w)));
}

void FrameExtractor::place(const Object& o, double alpha, const glm::dvec3& origin, glm::mat4* out) const {
  // Display between simulation ticks: objects that moved during the last tick are drawn at
  // lerp(prev, world, alpha), and their motion vectors start one tick earlier (alpha - 1).
  if (!o.moved) {
    out[0] = out[1] = relative_to(*o.world, origin);
    return;
  }
  if (alpha >= 1.0) {
    out[0] = relative_to(*o.world, origin);
    out[1] = relative_to(*o.prev_world, origin);
    return;
  }
  out[0] = relative_to(interpolate_ticks(*o.prev_world, *o.world, alpha), origin);
  out[1] = relative_to(interpolate_ticks(*o.prev_world, *o.world, alpha - 1.0), origin);
}

void FrameExtractor::use_skinned_vertices(const Object& object, std::vector<render::DrawPart>& parts,
                                          std::size_t first) {
  if (!object.skinned) return;
  const SkinnedMesh& s = *object.skinned;
  for (std::size_t p = first; p < parts.size(); ++p) {
    const uint32_t local = parts[p].primitive - s.first_primitive;  // wraps above the range when below it
    if (local < s.primitive_vertex_offsets.size() && s.primitive_vertex_offsets[local] != kNotSkinned)
      parts[p].skinned_vertex_offset = object.skinned_base + static_cast<int32_t>(s.primitive_vertex_offsets[local]);
  }
}

void bake_color_luts(jobs::JobScheduler& scheduler, render::ColorCorrection& c, std::size_t slices_per_job) {
  const uint32_t n = c.lut_size;
  const std::size_t texels = std::size_t(n) * n * n;
  c.near_lut.resize(texels);
  c.far_lut.resize(texels);
  // Slices [0, n) are the near LUT's, [n, 2n) the far one's.
  check(jobs::parallel_for(scheduler, 0, 2 * std::size_t(n), slices_per_job,
                           [&](std::size_t a, std::size_t b) {
                             for (std::size_t s = a; s < b; ++s) {
                               const bool far = s >= n;
                               const auto slice = static_cast<uint32_t>(far ? s - n : s);
                               render::bake_color_lut(far ? c.far_grade : c.near_grade, n, slice, slice + 1,
                                                      far ? c.far_lut.data() : c.near_lut.data());
                             }
                           }),
        "colour LUT bake");
}

void FrameExtractor::extract(jobs::JobScheduler& scheduler, const ecs::Registry& registry,
                             std::span<const render::DrawTree> trees, const CameraView& camera,
                             render::FrameDescription& frame, ExtractionStats& stats) {
  stats = ExtractionStats{};
  // The frame's space: the world relative to the camera (or the world's own origin).
  const glm::dvec3 origin = settings_.camera_relative ? glm::dvec3(camera.world[3]) : glm::dvec3(0.0);
  frame.origin = origin;
  const glm::mat4 camera_world = relative_to(camera.world, origin);
  frame.view = render::make_view(camera_world, camera.yfov, camera.aspect, camera.znear, camera.zfar);
  // Last frame's camera in this frame's space (the origin has moved with the camera since).
  glm::mat4 prev_view = frame.view.view;
  if (camera.has_prev) {
    glm::dmat4 prev = camera.prev_world;
    prev[3] -= glm::dvec4(origin, 0.0);
    prev_view = glm::mat4(glm::inverse(prev));
    frame.view.prev_view_proj = camera.prev_proj * prev_view;
  }
  const glm::mat4 view_proj = frame.view.proj * frame.view.view;
  const render::Frustum frustum = render::frustum_from(view_proj);
  render::DrawContext draw_ctx;
  draw_ctx.eye = glm::vec3(camera_world[3]);
  draw_ctx.proj_scale_y = std::abs(frame.view.proj[1][1]);
  draw_ctx.pass = render::kDrawPassMain;
  draw_ctx.lod_bias =
      settings_.lod_bias * (camera.pixel_height > 0.0f ? camera.pixel_height / render::kLodReferenceHeight : 1.0f);

  // 1. gather (the weapon view-model apart: it has its own pass)
  objects_.clear();
  skinned_objects_.clear();
  weapon_objects_.clear();
  const WeaponViewModel* weapon = nullptr;
  std::size_t skinned_vertices = 0;
  // The optional components' pools, looked up once (a try_get per entity is a hash lookup each).
  const auto* weapon_pool = registry.find_pool<WeaponViewModel>();
  const auto* skinned_pool = registry.find_pool<SkinnedMesh>();
  const auto* path_pool = registry.find_pool<PathFollower>();
  registry.view<const WorldTransform, const MeshRenderer>().each(
      [&](ecs::Entity e, const WorldTransform& w, const MeshRenderer& m) {
        if (const WeaponViewModel* vm = weapon_pool ? weapon_pool->try_get(e) : nullptr) {
          if (!weapon) weapon = vm;
          weapon_objects_.push_back(
              {&w.world, &w.prev_world, m.draw_tree, nullptr, -1, render::kDrawNoDecals, w.world != w.prev_world,
               MeshRenderer::kNoLightmaps});
          return;
        }
        const SkinnedMesh* s = skinned_pool ? skinned_pool->try_get(e) : nullptr;
        const bool moved = w.world != w.prev_world;
        const bool moving = moved || (path_pool && path_pool->try_get(e) != nullptr);
        const uint32_t flags = !m.receives_decals || s || moving ? render::kDrawNoDecals : 0u;
        // Not posed yet (before the first tick's skinning): its vertices are in bind space, which
        // for a glTF skin is not the model's placement (the Fox's is 100x its size, at the
        // origin), so it is not drawn at all until the animation system has skinned it.
        if (s && (s->skinned_frames == 0 || s->vertices.empty() || s->prev_positions.size() != s->vertices.size()))
          return;
        if (s) skinned_objects_.push_back(static_cast<uint32_t>(objects_.size()));
        // A lightmapped object that moves or is skinned has no valid lightmap: it takes the IBL.
        const bool lightmapped = m.lightmaps >= 0 && std::size_t(m.lightmaps) < lightmap_bindings_.size() && !s && !moving;
        objects_.push_back(
            {&w.world, &w.prev_world, m.draw_tree, s, s ? static_cast<int32_t>(skinned_vertices) : -1, flags, moved,
             lightmapped ? m.lightmaps : MeshRenderer::kNoLightmaps});
        if (s) skinned_vertices += s->vertices.size();
      });
  for (const std::vector<Object>* list : {&objects_, &weapon_objects_})
    for (const Object& o : *list)
      if (o.tree >= trees.size())
      throw std::out_of_range("MeshRenderer names draw tree " + std::to_string(o.tree) + " of " +
                              std::to_string(trees.size()));
  const double alpha = std::clamp(double(camera.tick_alpha), 0.0, 1.0);
  weapon_placed_.resize(2 * weapon_objects_.size());
  for (std::size_t i = 0; i < weapon_objects_.size(); ++i) place(weapon_objects_[i], alpha, origin, &weapon_placed_[2 * i]);
  if (skinned_vertices > static_cast<std::size_t>(INT32_MAX))
    throw std::length_error("extraction: " + std::to_string(skinned_vertices) + " skinned vertices in one frame");
  frame.skinned_vertices.resize(skinned_vertices);
  frame.skinned_prev_positions.resize(skinned_vertices);
  check(jobs::parallel_for(scheduler, 0, skinned_objects_.size(), 1,
                           [&](std::size_t a, std::size_t b) {
                             for (std::size_t k = a; k < b; ++k) {
                               const Object& o = objects_[skinned_objects_[k]];
                               std::copy(o.skinned->vertices.begin(), o.skinned->vertices.end(),
                                         frame.skinned_vertices.begin() + o.skinned_base);
                               std::copy(o.skinned->prev_positions.begin(), o.skinned->prev_positions.end(),
                                         frame.skinned_prev_positions.begin() + o.skinned_base);
                             }
                           }),
        "skinned vertex copy");
  lights_.clear();
  registry.view<const WorldTransform, const LightComponent>().each([&](const WorldTransform& w, const LightComponent& l) {
    if (!l.enabled) return;
    render::LocalLight light = l.light;
    const glm::mat4 world =
        relative_to(alpha < 1.0 ? interpolate_ticks(w.prev_world, w.world, alpha) : w.world, origin);
    light.position = glm::vec3(world[3]);
    light.direction = -glm::normalize(glm::vec3(world[2]));
    lights_.push_back(light);
  });
  frame.suns.clear();
  registry.view<const SunComponent>().each([&](const SunComponent& s) {
    if (s.enabled) frame.suns.push_back(s.sun);
  });
  frame.sky = render::Sky{};
  registry.view<const SkyComponent>().each([&](const SkyComponent& s) {
    if (s.enabled) frame.sky = s.sky;
  });
  // 7. post-processing: the first enabled component, its LUTs baked as jobs.
  // The LUTs' storage is kept across frames (a steady frame allocates nothing).
  std::vector<uint32_t> near_lut = std::move(frame.post.color.near_lut);
  std::vector<uint32_t> far_lut = std::move(frame.post.color.far_lut);
  const render::PostProcess* post = post_override_ ? &*post_override_ : nullptr;
  if (!post_override_)
    registry.view<const PostProcessComponent>().each([&](const PostProcessComponent& p) {
      if (p.enabled && !post) post = &p.post;
    });
  frame.post = post ? *post : render::PostProcess{};
  frame.post.color.near_lut = std::move(near_lut);
  frame.post.color.far_lut = std::move(far_lut);
  frame.post.frame_index = frames_extracted_++;
  if (frame.post.color.enabled) {
    render::validate_post(frame.post, post_override_ ? "the post-processing override" : "PostProcessComponent");
    bake_color_luts(scheduler, frame.post.color);
  } else {
    frame.post.color.near_lut.clear();
    frame.post.color.far_lut.clear();
  }

  // 2. place (the frame's matrices) and cull (objects and lights in one parallel_for each)
  const std::size_t n = objects_.size();
  placed_.resize(2 * n);
  object_spheres_.resize(n);
  object_visible_.resize(n);
  check(jobs::parallel_for(scheduler, 0, n, settings_.grain,
                           [&](std::size_t a, std::size_t b) {
                             for (std::size_t i = a; i < b; ++i) {
                               place(objects_[i], alpha, origin, &placed_[2 * i]);
                               const render::DrawTree& t = trees[objects_[i].tree];
                               const SkinnedMesh* skin = objects_[i].skinned;
                               object_spheres_[i] =
                                   skin ? render::bounding_sphere(skin->bounds.min, skin->bounds.max, placed_[2 * i])
                                        : render::bounding_sphere(t.bounds_min, t.bounds_max, placed_[2 * i]);
                             }
                             render::cull_spheres(std::span(object_spheres_).subspan(a, b - a), frustum,
                                                  std::span(object_visible_).subspan(a, b - a));
                           }),
        "object culling");
  light_spheres_.resize(lights_.size());
  light_visible_.resize(lights_.size());
  for (std::size_t i = 0; i < lights_.size(); ++i) light_spheres_[i] = glm::vec4(lights_[i].position, lights_[i].radius);
  check(jobs::parallel_for(scheduler, 0, lights_.size(), settings_.grain,
                           [&](std::size_t a, std::size_t b) {
                             render::cull_spheres(std::span(light_spheres_).subspan(a, b - a), frustum,
                                                  std::span(light_visible_).subspan(a, b - a));
                           }),
        "light culling");

  // 8. image-based lighting: its own job, beside steps 3 to 6 until finish_ibl below. The guard
  // waits for it on every way out of this function (the job reads this frame's arrays).
  jobs::Counter ibl_done;
  auto ibl_job = [&] { run_ibl(scheduler, frame); };
  struct WaitOnExit {
    jobs::JobScheduler& scheduler;
    jobs::Counter& counter;
    bool active = false;
    ~WaitOnExit() {
      if (active) (void)scheduler.wait(counter);
    }
  } ibl_guard{scheduler, ibl_done};
  if (prepare_ibl(registry, trees, alpha, frame, stats)) {
    scheduler.run(jobs::job_from(ibl_job, jobs::Priority::Normal, jobs::StackSize::Large), ibl_done);
    ibl_guard.active = true;
  }

  // 3. build the display list, one chunk per job, concatenated in chunk order
  frame.opaque.clear();
  uint32_t unused_culled = 0, unused_small = 0;  // objects_culled is counted from object_visible_
  lod_main_.resize(n);
  build_display_list(
      scheduler, trees, draw_ctx, [&](std::size_t i) { return object_visible_[i] ? kDrawn : kCulled; },
      /*casters_only=*/false, frame.opaque, unused_culled, unused_small, "display list",
      camera.lod_hysteresis ? lod_main_.data() : nullptr, &part_objects_);
  for (std::size_t i = 0; i < n; ++i) stats.lod_coarser_objects += object_visible_[i] && lod_main_[i] > 1 ? 1 : 0;
  frame.lights.clear();
  for (std::size_t i = 0; i < lights_.size(); ++i)
    if (light_visible_[i]) frame.lights.push_back(lights_[i]);
  extract_transparents(scheduler, trees, frame, stats);
  // Lightmapped objects' parts name their lightmap part (a part whose primitive has none, a
  // coarser LOD say, keeps the ambient term).
  for (std::size_t p = 0; p < frame.opaque.size(); ++p) {
    const int32_t b = objects_[part_objects_[p]].lightmaps;
    if (b < 0) continue;
    for (const LightmapBinding& binding : lightmap_bindings_[std::size_t(b)])
      if (binding.primitive == frame.opaque[p].primitive) frame.opaque[p].lightmap = binding.part;
  }
  if (settings_.front_to_back) order_front_to_back(frame);
  extract_particles(scheduler, registry, frustum, alpha, origin, frame, stats);

  // The weapon view-model: its own projection (last frame's view under it for its motion
  // vectors), every part drawn (it is always in view).
  frame.weapon.clear();
  if (weapon) {
    const float yfov = weapon->yfov > 0.0f ? weapon->yfov : camera.yfov;
    frame.view.weapon_proj = render::perspective(yfov, camera.aspect, weapon->znear, weapon->zfar);
    frame.view.prev_weapon_view_proj = frame.view.weapon_proj * prev_view;
    for (std::size_t i = 0; i < weapon_objects_.size(); ++i) {
      const std::size_t first = frame.weapon.size();
      render::evaluate_draw_tree(trees[weapon_objects_[i].tree], weapon_placed_[2 * i], weapon_placed_[2 * i + 1],
                                 draw_ctx, frame.weapon);
      for (std::size_t p = first; p < frame.weapon.size(); ++p) {
        frame.weapon[p].flags |= weapon_objects_[i].flags;
        frame.weapon[p].ibl = weapon_ibl_[i];
      }
    }
  }
  stats.weapon_parts = static_cast<uint32_t>(frame.weapon.size());

  // 4. shadow lists, in light order
  frame.shadow_lists.clear();
  // The shadow's fade is decided here, once: the renderer takes it from the light.
  for (render::LocalLight& light : frame.lights) {
    light.shadow_list = -1;
    light.shadow_strength = render::shadow_strength(light, render::light_angular_size(light, draw_ctx.eye));
    if (light.shadow_strength <= 0.0f) continue;  // not casting, or faded out
    build_shadow_list(scheduler, trees, draw_ctx, origin, light, frame, stats);
  }

  // 5. decals: the visible projection boxes, oldest first, faded over the last fifth of their
  // lifetime (the decal pass draws them in this order, so newer ones land on top)
  frame.decals.clear();
  decal_order_.clear();
  const ecs::Pool<WorldTransform>* placements = registry.find_pool<WorldTransform>();  // once, not per decal
  registry.view<const Transform, const DecalComponent>().each(
      [&](ecs::Entity e, const Transform& t, const DecalComponent& d) {
        render::Decal decal;
        glm::vec3 position(t.position - origin);
        DecalComponent placed = d;
        if (const WorldTransform* w = placements ? placements->try_get(e) : nullptr) {
          // Placed by the hierarchy (a decal under a parent follows it, a glTF node's decal is
          // the node's): the normal is in the entity's own frame, turned by its world rotation.
          const glm::dmat4 world = alpha < 1.0 ? interpolate_ticks(w->prev_world, w->world, alpha) : w->world;
          position = glm::vec3(glm::dvec3(world[3]) - origin);
          placed.normal = glm::vec3(glm::dmat3(world) * glm::dvec3(d.normal));
        }
        decal.box = decal_box(position, placed);
        decal.material = d.material;
        decal.opacity = d.lifetime > 0.0f ? std::clamp((d.lifetime - d.age) / (0.2f * d.lifetime), 0.0f, 1.0f) : 1.0f;
        const float radius = 0.5f * glm::length(glm::vec3(d.size, d.depth));
        if (decal.opacity <= 0.0f || !render::sphere_visible(frustum, position, radius)) {
          ++stats.decals_culled;
          return;
        }
        decal_order_.push_back({d.age, e, static_cast<uint32_t>(frame.decals.size())});
        frame.decals.push_back(decal);
      });
  std::sort(decal_order_.begin(), decal_order_.end(), [](const DecalOrder& a, const DecalOrder& b) {
    if (a.age != b.age) return a.age > b.age;
    return a.entity.index != b.entity.index ? a.entity.index < b.entity.index : a.entity.generation < b.entity.generation;
  });
  decals_sorted_.clear();
  for (const DecalOrder& o : decal_order_) decals_sorted_.push_back(frame.decals[o.slot]);
  frame.decals.swap(decals_sorted_);
  stats.decals = static_cast<uint32_t>(frame.decals.size());

  // 6. the sun's cascades: the first casting sun, one culling job per cascade
  frame.sun_shadow = render::SunShadow{};
  for (std::size_t s = 0; s < frame.suns.size(); ++s) {
    if (!frame.suns[s].cast_shadows) continue;
    frame.sun_shadow = render::compute_sun_shadow(frame.view, frame.suns[s], static_cast<uint32_t>(s), origin);
    for (uint32_t c = 0; c < frame.sun_shadow.count; ++c) build_cascade_list(scheduler, trees, draw_ctx, c, camera.lod_hysteresis, frame, stats);
    break;
  }

  if (ibl_guard.active) {
    ibl_guard.active = false;
    check(scheduler.wait(ibl_done), "ibl");
    finish_ibl(frame, stats);
  }

  stats.objects = static_cast<uint32_t>(n);
  for (uint8_t v : object_visible_) stats.objects_culled += v ? 0 : 1;
  stats.draw_parts = static_cast<uint32_t>(frame.opaque.size());
  stats.lights = static_cast<uint32_t>(lights_.size());
  stats.lights_culled = static_cast<uint32_t>(lights_.size() - frame.lights.size());
  stats.suns = static_cast<uint32_t>(frame.suns.size());
  stats.shadow_lists = static_cast<uint32_t>(frame.shadow_lists.size());
}

// One job per chunk of objects: `classify(i)` says whether object i is culled, small (skipped)
// or drawn; drawn objects' DrawTrees are walked with `lod_ctx` (shadow casters only when
// `casters_only`) into per-chunk lists appended to `out` in chunk order, so the list is the
// same for any worker count. Serves the main view, every shadow map and every cascade.
template <class Classify>
void FrameExtractor::build_display_list(jobs::JobScheduler& scheduler, std::span<const render::DrawTree> trees,
                                        const render::DrawContext& lod_ctx, const Classify& classify,
                                        bool casters_only, std::vector<render::DrawPart>& out, uint32_t& culled,
                                        uint32_t& small, const char* step, uint8_t* lod_memory,
                                        std::vector<uint32_t>* part_objects) {
  const std::size_t n = objects_.size();
  keep_.resize(n);
  const std::size_t chunks = jobs::chunk_count(0, n, settings_.grain);
  if (chunk_parts_.size() < chunks) chunk_parts_.resize(chunks);
  if (part_objects && chunk_objects_.size() < chunks) chunk_objects_.resize(chunks);
  check(jobs::parallel_for(scheduler, 0, n, settings_.grain,
                           [&](std::size_t a, std::size_t b) {
                             std::vector<render::DrawPart>& chunk = chunk_parts_[a / settings_.grain];
                             chunk.clear();
                             if (part_objects) chunk_objects_[a / settings_.grain].clear();
                             for (std::size_t i = a; i < b; ++i) {
                               const uint8_t keep = classify(i);
                               keep_[i] = keep;
                               if (keep != kDrawn) continue;
                               const std::size_t first = chunk.size();
                               render::evaluate_draw_tree(trees[objects_[i].tree], placed_[2 * i],
                                                          placed_[2 * i + 1], lod_ctx, chunk,
                                                          lod_memory ? lod_memory + i : nullptr);
                               use_skinned_vertices(objects_[i], chunk, first);
                               for (std::size_t p = first; p < chunk.size(); ++p) chunk[p].flags |= objects_[i].flags;
                               if (casters_only) {
                                 std::size_t kept = first;
                                 for (std::size_t p = first; p < chunk.size(); ++p)
                                   if (chunk[p].flags & render::kDrawShadowCaster) chunk[kept++] = chunk[p];
                                 chunk.resize(kept);
                               }
                               // After the filter: one entry per part kept.
                               if (part_objects)
                                 chunk_objects_[a / settings_.grain].resize(chunk.size(), static_cast<uint32_t>(i));
                             }
                           }),
        step);
  for (std::size_t c = 0; c < chunks; ++c) out.insert(out.end(), chunk_parts_[c].begin(), chunk_parts_[c].end());
  if (part_objects) {
    part_objects->clear();
    for (std::size_t c = 0; c < chunks; ++c)
      part_objects->insert(part_objects->end(), chunk_objects_[c].begin(), chunk_objects_[c].end());
  }
  for (uint8_t k : keep_) {
    culled += k == kCulled ? 1 : 0;
    small += k == kSmall ? 1 : 0;
  }
}

uint64_t FrameExtractor::shadow_cache_key(const render::LocalLight& light, const glm::dvec3& origin,
                                          const render::ShadowList& list) const {
  XXH3_state_t state;  // XXH3-64 over the values' bytes, as the replays' state hashes
  XXH3_64bits_reset(&state);
  const auto add = [&state](const auto& v) { XXH3_64bits_update(&state, &v, sizeof v); };
  // The light in world space: its frame-space position is camera-relative, so back to the world
  // and onto a 1/1024 m grid (a static light's float position differs by the camera's rounding).
  const glm::dvec3 world = glm::dvec3(light.position) + origin;
  for (int c = 0; c < 3; ++c) add(std::llround(world[c] * 1024.0));
  add(light.type);
  add(light.radius);
  add(light.direction);
  add(light.outer_angle);
  add(list.faces);
  for (std::size_t p = 0; p < list.parts.size(); ++p) {
    const render::DrawPart& part = list.parts[p];
    const Object& object = objects_[shadow_part_objects_[p]];
    if (part.skinned_vertex_offset >= 0 || object.moved) return 0;  // drawn anew every frame
    add(part.primitive);
    add(*object.world);  // the ECS's, in double: the same bits while it stays put
  }
  const uint64_t h = XXH3_64bits_digest(&state);
  return h == 0 ? 1 : h;
}

void FrameExtractor::build_shadow_list(jobs::JobScheduler& scheduler, std::span<const render::DrawTree> trees,
                                       const render::DrawContext& screen, const glm::dvec3& origin,
                                       render::LocalLight& light, render::FrameDescription& frame,
                                       ExtractionStats& stats) {
  render::ShadowList list;
  const bool cube = light.type == render::LocalLightType::point;
  list.faces = cube ? 6 : 1;
  if (cube)
    list.view_proj = render::point_shadow_view_projs(light);
  else
    list.view_proj[0] = render::spot_shadow_view_proj(light);
  // A point light's culling volume is its sphere; a spot's, its frustum.
  const render::Frustum frustum = render::frustum_from(list.view_proj[0]);
  const glm::vec4 light_sphere(light.position, light.radius);
  // The shadow map's "screen": sizes are relative to its height, seen from the light.
  render::DrawContext shadow_ctx;
  shadow_ctx.eye = light.position;
  shadow_ctx.proj_scale_y = 1.0f / std::tan(0.5f * (cube ? render::point_shadow_fov() : render::spot_shadow_fov(light)));
  shadow_ctx.pass = render::kDrawPassShadow;
  shadow_ctx.lod_bias = settings_.lod_bias;
  const float min_size = settings_.shadow_min_object_size;

  build_display_list(
      scheduler, trees, shadow_ctx,
      [&](std::size_t i) {
        const glm::vec4& s = object_spheres_[i];
        const bool inside = cube ? glm::length(glm::vec3(s) - glm::vec3(light_sphere)) < s.w + light_sphere.w
                                 : render::sphere_visible(frustum, glm::vec3(s), s.w);
        if (!inside) return kCulled;
        const bool small =
            render::screen_size(s, shadow_ctx) < min_size && render::screen_size(s, screen) < min_size;
        return small ? kSmall : kDrawn;
      },
      /*casters_only=*/true, list.parts, stats.shadow_objects_culled, stats.shadow_objects_small, "shadow culling",
      nullptr, &shadow_part_objects_);
  list.cache_key = shadow_cache_key(light, origin, list);
  stats.shadow_parts += static_cast<uint32_t>(list.parts.size());
  light.shadow_list = static_cast<int32_t>(frame.shadow_lists.size());
  frame.shadow_lists.push_back(std::move(list));
}

void FrameExtractor::build_cascade_list(jobs::JobScheduler& scheduler, std::span<const render::DrawTree> trees,
                                        const render::DrawContext& screen, uint32_t cascade, bool hysteresis,
                                        render::FrameDescription& frame, ExtractionStats& stats) {
  render::SunShadow& sun = frame.sun_shadow;
  const glm::mat4& view_proj = sun.view_proj[cascade];
  const float map_size = sun.texel_world[cascade] * float(render::kCascadeSize);  // world units across
  // LODs by the cascade's own texels: a level is good where its error spans at most the pixel
  // error in texels, as a screen's pixels (the thresholds assume kLodReferenceHeight of them).
  render::DrawContext lod_ctx = screen;
  lod_ctx.pass = render::kDrawPassShadow;
  lod_ctx.ortho_extent = map_size;
  lod_ctx.lod_bias = settings_.lod_bias * float(render::kCascadeSize) / render::kLodReferenceHeight;
  const float min_size = settings_.shadow_min_object_size;
  std::vector<render::DrawPart>& parts = sun.parts[cascade];
  parts.clear();
  std::vector<uint8_t>& memory = lod_cascade_[cascade];
  memory.resize(objects_.size());
  build_display_list(
      scheduler, trees, lod_ctx,
      [&](std::size_t i) {
        const glm::vec4& s = object_spheres_[i];
        if (!render::cascade_caster_visible(view_proj, s)) return kCulled;
        const bool small = 2.0f * s.w / map_size < min_size && render::screen_size(s, screen) < min_size;
        return small ? kSmall : kDrawn;
      },
      /*casters_only=*/true, parts, stats.cascade_objects_culled, stats.cascade_objects_small, "cascade culling",
      hysteresis ? memory.data() : nullptr);
  for (std::size_t i = 0; i < memory.size(); ++i) stats.cascade_lod_coarser_objects += keep_[i] == kDrawn && memory[i] > 1 ? 1 : 0;
  stats.cascade_parts += static_cast<uint32_t>(parts.size());
}

// The display list nearest first (render::front_to_back_order), its parts' objects with it.
void FrameExtractor::order_front_to_back(render::FrameDescription& frame) {
  render::front_to_back_order(frame.opaque, frame.view.view, primitive_bounds_, draw_order_);
  sorted_parts_.clear();
  sorted_objects_.clear();
  for (const auto& [key, index] : draw_order_) {
    sorted_parts_.push_back(frame.opaque[index]);
    sorted_objects_.push_back(part_objects_[index]);
  }
  frame.opaque.swap(sorted_parts_);
  part_objects_.swap(sorted_objects_);
}

void FrameExtractor::extract_transparents(jobs::JobScheduler& scheduler, std::span<const render::DrawTree> trees,
                                          render::FrameDescription& frame, ExtractionStats& stats) {
  frame.transparent.clear();
  transparent_objects_.clear();
  std::size_t kept = 0;
  for (std::size_t p = 0; p < frame.opaque.size(); ++p) {
    if (frame.opaque[p].flags & render::kDrawTransparent) {
      frame.transparent.push_back({frame.opaque[p]});
      transparent_objects_.push_back(part_objects_[p]);
    } else {
      part_objects_[kept] = part_objects_[p];
      frame.opaque[kept++] = frame.opaque[p];
    }
  }
  frame.opaque.resize(kept);
  part_objects_.resize(kept);
  // Per part, its object's bounds in the frame's space (or its primitive's, with
  // transparent_per_primitive): the lights that matter most there and the depth it sorts by.
  // Parts of one object share both, so they keep their list order.
  check(jobs::parallel_for(scheduler, 0, frame.transparent.size(), settings_.grain,
                           [&](std::size_t a, std::size_t b) {
                             for (std::size_t k = a; k < b; ++k) {
                               const std::size_t i = transparent_objects_[k];
                               const render::DrawTree& t = trees[objects_[i].tree];
                               const SkinnedMesh* skin = objects_[i].skinned;
                               render::TransparentPart& part = frame.transparent[k];
                               const bool own = settings_.transparent_per_primitive && !skin &&
                                                part.part.primitive < primitive_bounds_.size();
                               const render::Bounds local = own    ? primitive_bounds_[part.part.primitive]
                                                            : skin ? skin->bounds
                                                                   : render::Bounds{t.bounds_min, t.bounds_max};
                               const render::Bounds world =
                                   render::transform_bounds(local, own ? part.part.world : placed_[2 * i]);
                               part.lights = render::pick_transparent_lights(frame.lights, world);
                               part.view_depth =
                                   -(frame.view.view * glm::vec4(0.5f * (world.min + world.max), 1.0f)).z;
                             }
                           }),
        "transparent lights");
  render::sort_back_to_front(frame.transparent);
  stats.transparent_parts = static_cast<uint32_t>(frame.transparent.size());
}

}  // namespace halogen::gameplay
