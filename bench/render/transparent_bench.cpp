// The forward transparent pass where glass is large (issue 22): a window of glass filling most of
// the view, standing in the sun in front of a lit wall, a slab's shadow across its left half.
// Per setting the median over `--frames` frames (interleaved with the other settings') of the transparent pass's GPU time and of the
// whole frame, and the mean FLIP of the frame against the default's (the talk's: ambient term,
// no shadow on glass):
//   - transparent_sun_shadow off (the talk's "no shadows") and on (the first sun's cascades on
//     the glass, sun_shadow.glsl's 3x3 PCF);
//   - the glass's pre-baked light from the ambient term, from its IBL map (the probes' light,
//     issue 21, as extraction gives a transparent object) and from its nine coefficients.
// Run: build/bench/render/transparent_bench --frames 15 --out bench/render/results/transparent_bench.json
#include <cstdio>
#include <iterator>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "bench_common.h"
#include "halogen/render/cascades.h"
#include "halogen/render/context.h"
#include "halogen/render/ibl.h"
#include "halogen/render/image_error.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/render/transparent.h"

using namespace halogen;

namespace {

render::MaterialAsset material(glm::vec4 color, float roughness) {
  render::MaterialAsset m;
  m.base_color = color;
  m.metallic = 0.0f;
  m.roughness = roughness;
  m.alpha_blend = color.a < 1.0f;
  m.double_sided = m.alpha_blend;
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"transparent_bench: the forward pass under a large pane, its sun shadow and its IBL"};
  int frames = 15;
  uint32_t width = 640, height = 360;
  std::string out, images;
  app.add_option("--frames", frames, "frames timed per setting")->check(CLI::Range(1, 200));
  app.add_option("--images", images, "write each setting's frame here as <setting>.png");
  app.add_option("--width", width)->check(CLI::Range(16u, 4096u));
  app.add_option("--height", height)->check(CLI::Range(16u, 4096u));
  app.add_option("--out", out, "JSON output");
  CLI11_PARSE(app, argc, argv);

  render::Context ctx{render::ContextDesc{}};
  render::PipelineCache cache(ctx, "");
  render::DeferredRenderer renderer(ctx, cache, {width, height});
  render::SceneAsset asset;
  const uint32_t stone = render::add_material(asset, material(glm::vec4(0.5f, 0.48f, 0.45f, 1.0f), 0.8f));
  render::add_plane(asset, 30.0f, glm::mat4(1.0f), stone);
  render::add_box(asset, {8.0f, 4.0f, 0.2f}, glm::translate(glm::mat4(1.0f), {0.0f, 4.0f, -3.0f}), stone);
  // The slab, above and in front of the window's left half, out of view.
  render::add_box(asset, {2.0f, 0.1f, 2.0f}, glm::translate(glm::mat4(1.0f), {-2.0f, 7.0f, 4.0f}), stone);
  // The window: 7 x 3.6 m of pale green glass 3 m before the camera, about 85 % of the view.
  const uint32_t glass = render::add_material(asset, material(glm::vec4(0.6f, 0.8f, 0.75f, 0.35f), 0.15f));
  render::add_box(asset, {3.5f, 1.8f, 0.02f}, glm::translate(glm::mat4(1.0f), {0.0f, 1.9f, 0.0f}), glass);
  const auto scene = renderer.upload(asset);

  render::FrameDescription frame;
  frame.view = render::make_view(
      glm::inverse(glm::lookAt(glm::vec3(0.0f, 1.9f, 3.0f), glm::vec3(0.0f, 1.9f, -3.0f), glm::vec3(0, 1, 0))), 1.1f,
      float(width) / float(height), 0.1f, 60.0f);
  scene->append_draws(asset, glm::mat4(1.0f), frame.opaque);
  frame.ambient = glm::vec3(0.08f);
  render::DirectionalLight sun;
  sun.direction = glm::normalize(glm::vec3(0.2f, -1.0f, -1.0f));
  sun.intensity = 1.5f;
  sun.cast_shadows = true;
  frame.suns.push_back(sun);
  render::LocalLight lamp;
  lamp.position = glm::vec3(1.5f, 2.5f, -1.5f);
  lamp.radius = 6.0f;
  lamp.intensity = 1.5f;
  frame.lights.push_back(lamp);
  render::move_transparents(frame, asset);
  frame.sun_shadow = render::compute_sun_shadow(frame.view, sun, 0, frame.origin);
  for (uint32_t c = 0; c < frame.sun_shadow.count; ++c) frame.sun_shadow.parts[c] = frame.opaque;
  // The window's map, as extraction's IBL job makes it: a warm floor's bounce and a blue sky.
  render::FrameDescription ibl_frame = frame;
  render::Sh9 env = render::sh_constant(glm::vec3(0.05f));
  render::sh_add_directional(env, glm::vec3(0, 1, 0), glm::vec3(0.2f, 0.3f, 0.6f));
  render::sh_add_directional(env, glm::vec3(0, -1, 0), glm::vec3(0.3f, 0.25f, 0.15f));
  ibl_frame.ibl_sh = {render::sh_rotate(env, glm::mat3(frame.view.view))};
  ibl_frame.ibl_maps = {render::encode_ibl_map(ibl_frame.ibl_sh[0])};
  for (render::TransparentPart& t : ibl_frame.transparent) t.part.ibl = 0;

  struct Setting {
    const char* name;
    bool sun_shadow;
    int prebaked;  // 0 ambient, 1 IBL map, 2 IBL coefficients
  } settings[] = {{"default", false, 0}, {"sun_shadow", true, 0}, {"ibl_map", false, 1}, {"ibl_sh", false, 2},
                  {"ibl_map_sun_shadow", true, 1}};
  std::printf("%zu transparent parts, %ux%u, %u cascades\n", frame.transparent.size(), width, height,
              frame.sun_shadow.count);
  std::printf("%-20s %15s %12s %10s\n", "setting", "transparent ms", "frame ms", "FLIP");
  // Interleaved: each round renders every setting once, so a load that comes and goes on this
  // shared machine falls on all of them alike; the first round warms (pipelines, targets).
  constexpr std::size_t kSettings = std::size(settings);
  std::vector<double> pass_ms[kSettings], frame_ms[kSettings];
  render::HostImage image[kSettings];
  for (int round = 0; round <= frames; ++round)
    for (std::size_t k = 0; k < kSettings; ++k) {
      const Setting& s = settings[k];
      renderer.settings().transparent_sun_shadow = s.sun_shadow;
      renderer.settings().ibl_map = s.prebaked != 2;
      const render::FrameStats st = renderer.render(s.prebaked ? ibl_frame : frame, *scene);
      if (round == 0) {
        image[k] = renderer.read_output();
        continue;
      }
      pass_ms[k].push_back(bench::pass_ms(st, "transparent"));
      frame_ms[k].push_back(bench::gpu_ms(st));
    }
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t k = 0; k < kSettings; ++k) {
    const Setting& s = settings[k];
    if (!images.empty()) render::write_image(image[k], images + "/transparent_bench_" + s.name + ".png");
    const double flip = k == 0 ? 0.0 : render::flip(image[0], image[k]).mean;
    const double pm = bench::median(pass_ms[k]), fm = bench::median(frame_ms[k]);
    std::printf("%-20s %15.2f %12.2f %10.5f\n", s.name, pm, fm, flip);
    rows.push_back({{"setting", s.name}, {"transparent_gpu_ms", pm}, {"frame_gpu_ms", fm}, {"flip_mean_vs_default", flip},
                    {"width", width}, {"height", height}, {"frames", frames}});
  }
  if (!out.empty()) std::ofstream(out) << rows.dump(2) << "\n";
  return 0;
}
