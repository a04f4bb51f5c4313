// See frame_json.h.
#include "halogen/render/frame_json.h"

#include <nlohmann/json.hpp>

namespace halogen::render {
namespace {

using nlohmann::json;

json vec(const glm::vec3& v) { return json::array({v.x, v.y, v.z}); }
json mat(const glm::mat4& m) {
  json a = json::array();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) a.push_back(m[c][r]);
  return a;  // column-major, as GLM and GLSL store it
}

}  // namespace

std::string frame_to_json(const FrameDescription& f) {
  json j;
  j["origin"] = json::array({f.origin.x, f.origin.y, f.origin.z});  // positions below are relative to it
  j["view"] = {{"view", mat(f.view.view)}, {"proj", mat(f.view.proj)}, {"znear", f.view.znear}, {"zfar", f.view.zfar}};
  json draws = json::array();
  for (const DrawPart& d : f.opaque) {
    draws.push_back({{"primitive", d.primitive}, {"material", d.material}, {"flags", d.flags}, {"world", mat(d.world)}});
    if (d.skinned_vertex_offset >= 0) draws.back()["skinned_vertex_offset"] = d.skinned_vertex_offset;
  }
  j["opaque"] = draws;
  json transparent = json::array();
  for (const TransparentPart& t : f.transparent) {
    json lights = json::array();
    for (uint32_t l : t.lights)
      if (l != kNoLight) lights.push_back(l);
    transparent.push_back({{"primitive", t.part.primitive}, {"material", t.part.material}, {"flags", t.part.flags},
                           {"world", mat(t.part.world)}, {"lights", lights}, {"view_depth", t.view_depth}});
  }
  j["transparent"] = transparent;
  j["skinned_vertices"] = f.skinned_vertices.size();
  json suns = json::array();
  for (const DirectionalLight& s : f.suns)
    suns.push_back({{"direction", vec(s.direction)},
                    {"color", vec(s.color)},
                    {"intensity", s.intensity},
                    {"cast_shadows", s.cast_shadows},
                    {"cascades", {{"count", s.cascades.count},
                                  {"shadow_distance", s.cascades.shadow_distance},
                                  {"split_lambda", s.cascades.split_lambda},
                                  {"splits", s.cascades.splits},
                                  {"stabilize", s.cascades.stabilize}}}});
  j["suns"] = suns;
  json cascades = json::array();
  for (uint32_t c = 0; c < f.sun_shadow.count && c < kMaxCascades; ++c)
    cascades.push_back({{"split_far", f.sun_shadow.split_far[c]},
                        {"view_proj", mat(f.sun_shadow.view_proj[c])},
                        {"texel_world", f.sun_shadow.texel_world[c]},
                        {"parts", f.sun_shadow.parts[c].size()}});
  j["sun_shadow"] = {{"sun", f.sun_shadow.sun}, {"cascades", cascades}};
  j["sky"] = {{"enabled", f.sky.enabled},
              {"zenith", vec(f.sky.zenith)},
              {"horizon", vec(f.sky.horizon)},
              {"ground", vec(f.sky.ground)},
              {"sun_disc", f.sky.sun_disc}};
  const PostProcess& p = f.post;
  auto grade = [&](const ColorGrade& g) {
    return json{{"shadows", vec(g.shadows)}, {"midtones", vec(g.midtones)}, {"highlights", vec(g.highlights)},
                {"contrast", g.contrast},    {"brightness", g.brightness}};
  };
  j["post"] = {{"active", post_active(p)},
               {"exposure", p.exposure},
               {"tone", tone_curve_name(p.tone)},
               {"white", p.white},
               {"bloom", {{"enabled", p.bloom.enabled}, {"threshold", p.bloom.threshold}, {"knee", p.bloom.knee},
                          {"intensity", p.bloom.intensity}, {"levels", p.bloom.levels}}},
               {"color", {{"enabled", p.color.enabled}, {"near", grade(p.color.near_grade)},
                          {"far", grade(p.color.far_grade)}, {"near_depth", p.color.near_depth},
                          {"far_depth", p.color.far_depth}, {"lut_size", p.color.lut_size}}},
               {"grain", {{"enabled", p.grain.enabled}, {"intensity", p.grain.intensity}}},
               {"motion_blur", {{"enabled", p.motion_blur.enabled}, {"shutter", p.motion_blur.shutter},
                                {"threshold_px", p.motion_blur.threshold_px}}},
               {"dof", {{"enabled", p.dof.enabled}, {"focus_distance", p.dof.focus_distance},
                        {"focus_range", p.dof.focus_range}, {"transition", p.dof.transition},
                        {"max_radius_px", p.dof.max_radius_px}}},
               {"lens", {{"enabled", p.lens.enabled}, {"intensity", p.lens.intensity}, {"ghosts", p.lens.ghosts},
                         {"ghost_spacing", p.lens.ghost_spacing}, {"halo_radius", p.lens.halo_radius},
                         {"halo_intensity", p.lens.halo_intensity}}},
               {"frame_index", p.frame_index}};
  json lights = json::array();
  for (const LocalLight& l : f.lights)
    lights.push_back({{"type", l.type == LocalLightType::spot ? "spot" : "point"},
                      {"position", vec(l.position)},
                      {"radius", l.radius},
                      {"color", vec(l.color)},
                      {"intensity", l.intensity},
                      {"direction", vec(l.direction)},
                      {"inner_angle", l.inner_angle},
                      {"outer_angle", l.outer_angle},
                      {"cast_shadows", l.cast_shadows},
                      {"shadow_list", l.shadow_list},
                      {"shadow_strength", l.shadow_strength}});
  j["lights"] = lights;
  json shadow_lists = json::array();
  for (const ShadowList& l : f.shadow_lists) {
    json faces = json::array();
    for (uint32_t i = 0; i < l.faces && i < 6; ++i) faces.push_back(mat(l.view_proj[i]));
    shadow_lists.push_back({{"view_proj", faces}, {"parts", l.parts.size()}});
  }
  j["shadow_lists"] = shadow_lists;
  json decals = json::array();
  for (const Decal& d : f.decals) decals.push_back({{"box", mat(d.box)}, {"material", d.material}, {"opacity", d.opacity}});
  j["decals"] = decals;
  j["ambient"] = vec(f.ambient);
  j["background"] = vec(f.background);
  return j.dump(1);
}

std::string stats_to_json(const FrameStats& s) {
  json j;
  json passes = json::array();
  for (const PassStats& p : s.passes) passes.push_back({{"name", p.name}, {"recorded", p.recorded}, {"culled", p.culled}, {"gpu_ms", p.gpu_ms}, {"timed", p.timed}});
  j["passes"] = passes;
  json lights = json::array();
  for (const LightStats& l : s.lights)
    lights.push_back({{"queried", l.queried},
                      {"tiled", l.tiled},
                      {"lit_samples", l.lit_samples},
                      {"lit_pixels", l.lit_pixels},
                      {"pixels_per_sample", l.pixels_per_sample},
                      {"marked", l.marked},
                      {"camera_inside", l.camera_inside},
                      {"lit_nothing", l.lit_nothing},
                      {"shadowed", l.shadowed},
                      {"shadow_strength", l.shadow_strength},
                      {"shading_vertices", l.shading_vertices},
                      {"shading_fragments", l.shading_fragments},
                      {"shadow_vertices", l.shadow_vertices}});
  j["lights"] = lights;
  j["lights_submitted"] = s.lights_submitted;
  j["lights_lit_nothing"] = s.lights_lit_nothing;
  j["pixels_shaded"] = s.pixels_shaded;
  j["msaa_samples"] = s.msaa_samples;
  j["msaa_edge_pixels"] = s.msaa_edge_pixels;
  j["msaa_edge_share"] = s.msaa_edge_share;
  j["msaa_lighting"] = s.msaa_lighting;
  j["tiled_pixel_lights"] = s.tiled_pixel_lights;
  j["lights_unshadowed"] = s.lights_unshadowed;
  j["lights_tiled"] = s.lights_tiled;
  j["tiles"] = s.tiles;
  j["transparent_draws"] = s.transparent_draws;
  j["particle_draws"] = s.particle_draws;
  j["particle_quads"] = s.particle_quads;
  j["particle_scale"] = s.particle_scale;
  j["shadow_maps"] = s.shadow_maps;
  j["shadow_maps_lit_nothing"] = s.shadow_maps_lit_nothing;
  j["shadow_maps_reused"] = s.shadow_maps_reused;
  j["shadow_draws"] = s.shadow_draws;
  j["cascades"] = s.cascades;
  j["cascades_lit_nothing"] = s.cascades_lit_nothing;
  j["cascade_draws"] = s.cascade_draws;
  j["cascade_vertices"] = s.cascade_vertices;
  j["observed"] = s.observed;
  j["sun_stencil"] = s.sun_stencil;
  j["sun_marked_pixels"] = s.sun_marked_pixels;
  j["draws"] = s.draws;
  j["triangles"] = s.triangles;
  j["cpu_record_ms"] = s.cpu_record_ms;
  j["frame_ms"] = s.frame_ms;
  return j.dump(1);
}

}  // namespace halogen::render
