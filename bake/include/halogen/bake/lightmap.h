// Lightmaps and per-texel sun occlusion for static geometry: a chart layout (a part's glTF
// TEXCOORD_1 when it has one, else charts of our own) and a path-traced bake into it.
//
// Layout (layout_lightmap): a part whose primitive has TEXCOORD_1 (PrimitiveAsset::uv1) within
// [0, 1] is one chart: its UV square scaled to `texels_per_metre` on average (its world area
// over its UV area; less where that would not fit a page). Otherwise (no TEXCOORD_1, or one
// outside [0, 1] or of no area: a warning in the layout), per part, the triangles that share an edge (the same two vertex
// indices) and face the same way (normals within 0.8 degrees) form one planar chart: a box's
// faces, a floor's quad. Each chart is projected onto its plane at `texels_per_metre`
// (reduced for a chart wider than a page), given `padding` texels all round, and shelf-packed
// into square pages, tallest first (ties by chart order: the same layout every time). UVs are
// per triangle corner, in texels of the chart's page.
//
// Bake (bake_lightmap), per texel whose centre a chart triangle covers, at the point and normal
// there:
//   RGB: the light reaching the surface in the renderer's units (what RT0's intensity and the
//        geometry pass's pre-baked term would use): every local light with an exact shadow ray,
//        plus the indirect light, the mean of `samples` cosine-distributed paths (probes.h's
//        estimator: sky, emissive, bounces). The sun's direct light is left to the real-time
//        sun pass, which multiplies it by
//   A:   sun occlusion: the fraction of `sun_samples` shadow rays towards the first sun's disc
//        that escape (the talk's pre-baked sun visibility, G-buffer RT3.a).
// Texels no triangle covers take the mean of covered neighbours (`padding` passes), so bilinear
// lookups at chart edges do not reach black. Job items are bands of kBandRows rows of a chart
// (then the fill, per chart); seeded per texel, each texel written by one item: the same pages
// for any worker count. Called by the bake command (tools/bake_level.cpp), the
// bake tests and bench; the sandbox loads the result (baked_level.h), the renderer does not
// draw it yet (issue 21).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "halogen/bake/probes.h"
#include "halogen/bake/progress.h"
#include "halogen/bake/trace_scene.h"
#include "halogen/render/host_image.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::bake {

struct LightmapSettings {
  float texels_per_metre = 4.0f;
  uint32_t page_size = 512;
  uint32_t padding = 2;
  uint32_t samples = 64;      // indirect paths per texel
  uint32_t bounces = 1;       // after each path's first hit
  uint32_t sun_samples = 16;  // shadow rays per texel towards the sun's disc
  float sun_disc = 0.0087f;   // the disc's angular radius, radians (soft shadow edges)
  uint32_t seed = 1;
  // RGB includes the local lights' direct light (shadow rays). false: only the indirect paths,
  // which is what the renderer's geometry pass wants, its light passes adding the direct light
  // (the level bake).
  bool direct_lights = true;
  // The parts that get charts (indices into the TraceScene's parts); empty: every part. The
  // rest still cast shadows and bounce light.
  std::vector<uint32_t> parts;
};

struct ChartTriangle {
  uint32_t part = 0, triangle = 0;
  std::array<glm::vec2, 3> uv{};  // texels on the chart's page
};

struct Chart {
  uint32_t page = 0;
  glm::uvec2 origin{0}, size{0};   // texels, padding included
  uint32_t first_triangle = 0, triangle_count = 0;  // in LightmapLayout::triangles
};

struct LightmapLayout {
  uint32_t page_size = 0;
  uint32_t pages = 0;
  std::vector<Chart> charts;
  std::vector<ChartTriangle> triangles;  // grouped by chart
  std::vector<std::string> warnings;     // parts whose TEXCOORD_1 could not be used, and why
};

LightmapLayout layout_lightmap(const TraceScene& scene, const LightmapSettings& settings);

struct Lightmap {
  LightmapLayout layout;
  std::vector<render::HostImage> pages;  // RGBA32F: light, sun occlusion
  std::vector<uint8_t> covered;          // per page texel (page-major): 1 where a triangle covers its centre
  bool complete = false;
  double seconds = 0.0;
  uint64_t rays = 0;
  glm::vec4 texel(uint32_t page, uint32_t x, uint32_t y) const;
};

// Rows of a chart baked as one job item (and one progress step).
constexpr uint32_t kBandRows = 8;
// The job items (progress steps) bake_lightmap takes for `layout`: its charts' bands of rows.
uint64_t lightmap_work_items(const LightmapLayout& layout);

Lightmap bake_lightmap(jobs::JobScheduler& jobs, const TraceScene& scene, const StaticLights& lights,
                       const LightmapSettings& settings, const RunControl& control = {});

}  // namespace halogen::bake
