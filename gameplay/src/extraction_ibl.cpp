// Extraction step 8, image-based lighting (see extraction.h and render/ibl.h): the probes
// gathered and indexed, per object its four nearest blended, turned into view space and encoded
// as the talk's 8x8 map, as a job beside the other extraction steps.
#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "halogen/ecs/view.h"
#include "halogen/gameplay/extraction.h"
#include "halogen/gameplay/skinning.h"
#include "halogen/spu_jobs/parallel_for.h"

namespace halogen::gameplay {

namespace {

// The object's lookup point: the centre of its bounds, placed as it is drawn, in double.
glm::dvec3 bounds_centre(const glm::dmat4& world, const glm::vec3& min, const glm::vec3& max) {
  return glm::dvec3(world * glm::dvec4(glm::dvec3(0.5f * (min + max)), 1.0));
}

bool same_probes(const std::vector<render::ProbeSite>& a, const std::vector<render::ProbeSite>& b,
                 const std::vector<render::Sh9>& sa, const std::vector<render::Sh9>& sb) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].position != b[i].position || a[i].radius != b[i].radius || !(sa[i] == sb[i])) return false;
  return true;
}

}  // namespace

bool FrameExtractor::prepare_ibl(const ecs::Registry& registry, std::span<const render::DrawTree> trees, double alpha,
                                 render::FrameDescription& frame, ExtractionStats& stats) {
  frame.ibl_maps.clear();
  frame.ibl_sh.clear();
  object_ibl_.assign(objects_.size(), render::kNoIbl);
  weapon_ibl_.assign(weapon_objects_.size(), render::kNoIbl);
  ibl_objects_.clear();
  probes_ready_ = false;
  if (!settings_.ibl) return false;
  // The probes in registry order; the index is rebuilt (and the version counted up, which makes
  // every cached map stale) only when one of them changed.
  probe_sites_next_.clear();
  probe_sh_next_.clear();
  if (const auto* pool = registry.find_pool<ProbeComponent>())
    for (const ProbeComponent& p : pool->data()) {
      probe_sites_next_.push_back({p.position, p.radius});
      render::Sh9 sh;
      if (p.baked) sh.c = p.sh;
      else sh = render::sh_constant(ambient_);  // an unbaked probe stands for the ambient term
      probe_sh_next_.push_back(sh);
    }
  stats.probes = static_cast<uint32_t>(probe_sites_next_.size());
  if (probe_sites_next_.empty()) return false;
  if (probes_version_ == 0 || ambient_ != probes_ambient_ ||
      !same_probes(probe_sites_, probe_sites_next_, probe_sh_, probe_sh_next_)) {
    probes_ambient_ = ambient_;
    probe_sites_.swap(probe_sites_next_);
    probe_sh_.swap(probe_sh_next_);
    probe_index_.build(probe_sites_);
    ++probes_version_;
  }
  probes_ready_ = true;  // blend_probes_at may run (the particles' lights)
  // The objects: visible ones without a lightmap, or with transparent parts (the forward pass
  // draws no lightmaps: its parts take the map, the opaque ones keep their lightmaps), then the
  // weapon's (always in view). Cache slots follow the same order: object i's is i, weapon
  // object j's is objects + j.
  ibl_cache_.resize(objects_.size() + weapon_objects_.size());
  auto add = [&](const Object& o, std::size_t cache, int32_t& slot) {
    const glm::dmat4 world = o.moved && alpha < 1.0 ? interpolate_ticks(*o.prev_world, *o.world, alpha) : *o.world;
    const render::DrawTree& t = trees[o.tree];
    const glm::dvec3 point = o.skinned ? bounds_centre(world, o.skinned->bounds.min, o.skinned->bounds.max)
                                       : bounds_centre(world, t.bounds_min, t.bounds_max);
    slot = static_cast<int32_t>(ibl_objects_.size());
    ibl_objects_.push_back({point, static_cast<uint32_t>(cache)});
  };
  tree_transparent_.assign(trees.size(), 0);
  for (std::size_t t = 0; t < trees.size(); ++t)
    for (const render::DrawPartRef& part : trees[t].parts) tree_transparent_[t] |= (part.flags & render::kDrawTransparent) ? 1 : 0;
  for (std::size_t i = 0; i < objects_.size(); ++i)
    if (object_visible_[i] && (objects_[i].lightmaps < 0 || tree_transparent_[objects_[i].tree]))
      add(objects_[i], i, object_ibl_[i]);
  for (std::size_t j = 0; j < weapon_objects_.size(); ++j) add(weapon_objects_[j], objects_.size() + j, weapon_ibl_[j]);
  if (ibl_objects_.empty()) return false;
  frame.ibl_maps.resize(ibl_objects_.size());
  frame.ibl_sh.resize(ibl_objects_.size());
  ibl_rotation_ = glm::mat3(frame.view.view);
  ibl_reused_.store(0, std::memory_order_relaxed);
  return true;
}

render::Sh9 FrameExtractor::blend_probes_at(const glm::dvec3& point, const render::Sh9& ambient) const {
  render::ProbeHit hits[render::kIblProbes + 1];
  const uint32_t found = probe_index_.nearest(point, render::kIblProbes + 1, hits);
  const render::ProbeBlend blend = render::blend_probes(std::span(hits, found), probe_index_);
  render::Sh9 world = ambient;
  world *= blend.ambient;
  for (uint32_t p = 0; p < blend.count; ++p) {
    render::Sh9 s = probe_sh_[blend.probe[p]];
    s *= blend.weight[p];
    world += s;
  }
  return world;
}

void FrameExtractor::run_ibl(jobs::JobScheduler& scheduler, render::FrameDescription& frame) {
  const render::Sh9 ambient = render::sh_constant(ambient_);
  const jobs::JobStatus status = jobs::parallel_for(scheduler, 0, ibl_objects_.size(), 16, [&](std::size_t a, std::size_t b) {
    uint32_t reused = 0;
    for (std::size_t k = a; k < b; ++k) {
      const IblObject& o = ibl_objects_[k];
      IblCache& cache = ibl_cache_[o.cache];
      if (cache.version == probes_version_ && cache.point == o.point && cache.rotation == ibl_rotation_) {
        ++reused;
      } else {
        const render::Sh9 world = blend_probes_at(o.point, ambient);
        cache.point = o.point;
        cache.rotation = ibl_rotation_;
        cache.version = probes_version_;
        cache.sh = render::sh_rotate(world, ibl_rotation_);
        cache.map = render::encode_ibl_map(cache.sh);
      }
      frame.ibl_sh[k] = cache.sh;
      frame.ibl_maps[k] = cache.map;
    }
    ibl_reused_.fetch_add(reused, std::memory_order_relaxed);
  });
  if (!status.ok()) throw std::runtime_error(std::string("extraction ibl failed: ") + status.message);
}

void FrameExtractor::finish_ibl(render::FrameDescription& frame, ExtractionStats& stats) {
  for (std::size_t p = 0; p < frame.opaque.size(); ++p)  // a lightmapped object's opaque parts keep their lightmaps
    if (objects_[part_objects_[p]].lightmaps < 0) frame.opaque[p].ibl = object_ibl_[part_objects_[p]];
  for (std::size_t p = 0; p < frame.transparent.size(); ++p)
    frame.transparent[p].part.ibl = object_ibl_[transparent_objects_[p]];
  stats.ibl_objects = static_cast<uint32_t>(ibl_objects_.size());
  stats.ibl_maps_reused = ibl_reused_.load(std::memory_order_relaxed);
}

}  // namespace halogen::gameplay
