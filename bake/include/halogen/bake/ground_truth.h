// Ground truth: one FrameDescription rendered on the CPU by ray tracing, with the renderer's own
// light model and exact visibility, so that error_bench can say what the talk's approximations
// (shadow maps, PCF, cascades, biases, packing) cost. Per pixel: the camera ray through the pixel
// centre (or jittered samples, seeded per pixel), the material of the closest surface
// (material.h), then what the geometry and light passes add there:
//   P * (albedo + spec intensity) * occlusion + emissive                       (gbuffer.frag)
// (P the ambient term, or with GroundTruthSettings::indirect_samples the traced indirect light)
//   + per sun:   colour * intensity * V * phong(...)                           (sun.glsl)
//   + per point/spot light: colour * intensity * attenuation * V * phong(...)  (local_light.frag)
// with phong, light_attenuation and spot_falloff from the shared encoding header
// (render/data/include/halogen/render/shared/gbuffer_encoding.h), and V a shadow ray's 0 or 1 instead
// of a shadow-map lookup. Pixels no surface covers get the sky (sky.frag) or the background.
// Not traced: decals, the weapon view-model, transparent (forward) geometry; indirect light
// (direct light only, as the renderer: its ambient is the same constant). docs/BAKING.md.
// Called by error_bench, the bake tests and the halogen_trace tool.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "halogen/bake/progress.h"
#include "halogen/bake/tiles.h"
#include "halogen/bake/trace_scene.h"
#include "halogen/render/frame.h"
#include "halogen/render/host_image.h"
#include "halogen/render/srgb.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::bake {

// Which lights the shadow rays are traced for.
enum class Visibility : uint8_t {
  every_light,     // the physical truth: every sun and local light is occluded by the scene
  casting_lights,  // the lights the frame shadows (LocalLight::cast_shadows with a shadow list,
                   // DirectionalLight::cast_shadows), exactly and at full strength; the rest
                   // unshadowed, as the renderer leaves them: what error_bench compares against
  none,            // no shadow rays: the renderer with shadows off
};

struct GroundTruthSettings {
  uint32_t width = 1280;
  uint32_t height = 720;
  Visibility visibility = Visibility::every_light;
  // Samples per pixel: 1 is the pixel centre (what the rasteriser samples); more are jittered
  // uniformly over the pixel (seeded per pixel and sample) and averaged in linear light.
  uint32_t samples_per_pixel = 1;
  // The sun's light is min(V, the material's sun occlusion), as the renderer's
  // min(real-time shadow, G-buffer sun occlusion); false: V alone.
  bool material_sun_occlusion = true;
  // Indirect light: 0 is the renderer's ambient term (the constant the frame gives). Above 0,
  // the ambient is replaced by the light arriving through the scene, the mean of this many
  // cosine-distributed paths per pixel sample (the probes' and lightmaps' estimator: sky,
  // emissive surfaces, every light's bounces, `indirect_bounces` deep), seeded per pixel: the
  // truth a lightmapped or IBL frame is compared against.
  uint32_t indirect_samples = 0;
  uint32_t indirect_bounces = 2;
  uint32_t tile_size = kDefaultTileSize;
};

// Linear, unclamped, row-major with the top row first (the HostImage convention).
struct GroundTruth {
  uint32_t width = 0, height = 0;
  std::vector<glm::vec3> light;       // what the renderer's light accumulation would hold
  std::vector<glm::vec3> irradiance;  // the light reaching the surface, before albedo and Phong:
                                      // ambient * occlusion + sum of colour * attenuation * V * max(n.l, 0)
  bool complete = false;              // false: cancelled; nothing may be written from it
  double seconds = 0.0;
  uint64_t rays = 0;

  // RGBA32F of `light` (alpha 1), for EXR.
  render::HostImage light_image() const;
  // The display image the renderer's output pass makes: min(light, 1), sRGB-encoded RGBA8.
  render::HostImage display_image() const;
};

// Renders `frame` (its opaque parts, suns, local lights, sky, ambient) with `scene` (built from
// the same frame: TraceScene::of_frame). Runs as tiles on `jobs`; callable inside or outside a
// job. Non-finite lights are skipped, as the renderer skips them. Throws bake::Error on bad
// settings (a zero size, zero samples).
GroundTruth render_ground_truth(jobs::JobScheduler& jobs, const TraceScene& scene, const render::FrameDescription& frame,
                                const GroundTruthSettings& settings, const RunControl& control = {});

// Writes `gt` as `<stem>.exr` (linear light) and `<stem>.png` (display image), each through a
// temporary file renamed into place, so a failed or cancelled run never leaves half a file.
// Throws bake::Error for an incomplete `gt` or a failed write.
void write_ground_truth(const GroundTruth& gt, const std::string& stem);

// Linear [0, 1] -> 8-bit sRGB, rounded to nearest (what a UNORM_SRGB attachment stores).
using render::linear_to_srgb8;

}  // namespace halogen::bake
