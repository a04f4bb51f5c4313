// Post-processing costs and the colour LUT's error (issue 23; docs/BENCHMARKS.md "Post-
// processing"):
//   BM_LutBake/size:N/workers:W  the frame's two N^3 LUTs baked by extraction's job
//                                (gameplay::bake_color_luts) on W workers; counters: the worst
//                                and the mean error of the LUT (trilinear, as the post pass
//                                reads it) against the curves applied analytically, in 1/255,
//                                over 20,000 random inputs, for a strong grade
//   BM_PostPass/effect:E         a 1280x720 frame of a lit room with effect E on (0 exposure and
//                                ACES, 1 + bloom with 5 levels, 2 + the depth-blended LUTs, 3 +
//                                grain, 4 + lens reflections, 5 + depth of field focused at 3.5 m); manual time = the post passes' GPU time (post_lut,
//                                bloom_*, dof_*, post); counters: each of those passes' median
//   BM_MotionBlur/moving:M       the same frame with motion blur only (shutter 0.5): M = 0 still
//                                (nothing recorded: the output pass draws), M = 1 the camera
//                                turned 2 degrees since last frame (motion_tiles,
//                                motion_neighbors, motion_blur, post); manual time = those
//                                passes' GPU time
// Run: build/bench/render/post_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//        --benchmark_out=post_bench.json --benchmark_out_format=json
#include <algorithm>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <glm/gtc/matrix_transform.hpp>

#include "halogen/gameplay/extraction.h"
#include "halogen/render/context.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/post.h"
#include "halogen/render/procedural.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen {
namespace {

render::ColorGrade strong_grade(bool far) {
  render::ColorGrade g;
  g.shadows = far ? glm::vec3(0.0f, 0.03f, 0.08f) : glm::vec3(0.05f, -0.02f, 0.1f);
  g.midtones = far ? glm::vec3(0.85f, 0.95f, 1.15f) : glm::vec3(1.3f, 0.9f, 0.75f);
  g.highlights = far ? glm::vec3(1.0f) : glm::vec3(1.1f, 0.95f, 0.8f);
  g.contrast = far ? 0.9f : 1.25f;
  g.brightness = far ? 0.05f : 0.03f;
  return g;
}

void BM_LutBake(benchmark::State& state) {
  const auto size = static_cast<uint32_t>(state.range(0));
  jobs::SchedulerConfig config;
  config.threads = static_cast<uint32_t>(state.range(1));
  jobs::JobScheduler scheduler(config);
  render::ColorCorrection c;
  c.enabled = true;
  c.lut_size = size;
  c.near_grade = strong_grade(false);
  c.far_grade = strong_grade(true);
  for (auto _ : state) {
    const jobs::JobStatus status = scheduler.run_main([&] { gameplay::bake_color_luts(scheduler, c); });
    if (!status.ok()) state.SkipWithError(status.message);
    benchmark::DoNotOptimize(c.near_lut.data());
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  double worst = 0.0, sum = 0.0;
  constexpr int kSamples = 20000;
  for (int i = 0; i < kSamples; ++i) {
    const glm::vec3 e(u(rng), u(rng), u(rng));
    const glm::vec3 d = glm::abs(render::sample_color_lut(c.near_lut, size, e) - render::apply_color_grade(c.near_grade, e));
    worst = std::max({worst, double(d.x), double(d.y), double(d.z)});
    sum += (d.x + d.y + d.z) / 3.0;
  }
  state.counters["error_max_255"] = worst * 255.0;
  state.counters["error_mean_255"] = sum / kSamples * 255.0;
  state.counters["texels"] = 2.0 * size * size * size;
}
BENCHMARK(BM_LutBake)->ArgNames({"size", "workers"})->ArgsProduct({{16, 32, 64}, {1, 2}})->Unit(benchmark::kMillisecond);

constexpr uint32_t kW = 1280, kH = 720;

struct Frame {
  render::Context ctx{render::ContextDesc{}};
  render::PipelineCache cache{ctx, render::PipelineCache::default_folder()};
  render::DeferredRenderer renderer{ctx, cache, {kW, kH}};
  render::SceneAsset asset;
  std::unique_ptr<render::GpuScene> scene;
  render::FrameDescription frame;
  Frame() {
    render::MaterialAsset grey;
    grey.base_color = glm::vec4(0.6f, 0.6f, 0.6f, 1.0f);
    grey.metallic = 0.0f;
    grey.roughness = 0.6f;
    const uint32_t g = render::add_material(asset, grey);
    render::MaterialAsset glow = grey;
    glow.emissive = glm::vec3(1.9f, 1.6f, 1.1f);
    const uint32_t e = render::add_material(asset, glow);
    render::add_plane(asset, 80.0f, glm::mat4(1.0f), g);
    for (glm::vec3 at : {glm::vec3(-1.1f, 1.0f, -3.0f), glm::vec3(1.9f, 1.0f, -9.0f), glm::vec3(-5.0f, 1.0f, -27.0f)})
      render::add_box(asset, glm::vec3(0.5f, 1.0f, 0.5f), glm::translate(glm::mat4(1.0f), at), g);
    render::add_box(asset, glm::vec3(0.3f), glm::translate(glm::mat4(1.0f), glm::vec3(0.4f, 0.8f, -6.0f)), e);
    scene = renderer.upload(asset);
    frame.view = render::make_view(glm::inverse(glm::lookAt(glm::vec3(0.0f, 1.6f, 2.0f), glm::vec3(0.0f, 0.8f, -10.0f),
                                                            glm::vec3(0.0f, 1.0f, 0.0f))),
                                   0.9f, float(kW) / float(kH), 0.1f, 100.0f);
    scene->append_draws(asset, glm::mat4(1.0f), frame.opaque);
    frame.ambient = glm::vec3(0.25f);
  }
};

Frame& frame() {
  static Frame f;
  return f;
}

void BM_PostPass(benchmark::State& state) {
  Frame& b = frame();
  render::FrameDescription f = b.frame;
  const int64_t effect = state.range(0);
  f.post.exposure = 1.2f;
  f.post.tone = render::ToneCurve::aces;
  f.post.bloom.enabled = effect >= 1;
  if (effect >= 2) {
    f.post.color.enabled = true;
    f.post.color.near_grade = strong_grade(false);
    f.post.color.far_grade = strong_grade(true);
    render::bake_color_luts(f.post.color);
  }
  f.post.grain.enabled = effect >= 3;
  f.post.lens.enabled = effect >= 4;
  f.post.dof.enabled = effect >= 5;
  f.post.dof.focus_distance = 3.5f;
  b.renderer.render(f, *b.scene);  // pipelines made
  std::map<std::string, std::vector<double>> per_pass;
  for (auto _ : state) {
    const render::FrameStats s = b.renderer.render(f, *b.scene);
    double total = 0.0;
    for (const render::PassStats& p : s.passes) {
      const bool post = p.name == "post" || p.name == "post_lut" || p.name.rfind("bloom_", 0) == 0 ||
                        p.name.rfind("dof_", 0) == 0;
      if (!post || !p.recorded) continue;
      total += p.gpu_ms;
      per_pass[p.name].push_back(p.gpu_ms);
    }
    state.SetIterationTime(total / 1000.0);
  }
  for (auto& [name, times] : per_pass) {
    std::sort(times.begin(), times.end());
    state.counters[name + "_ms"] = times[times.size() / 2];
  }
}
BENCHMARK(BM_PostPass)->ArgName("effect")->DenseRange(0, 5)->UseManualTime()->Iterations(5)->Unit(benchmark::kMillisecond);

void BM_MotionBlur(benchmark::State& state) {
  Frame& b = frame();
  render::FrameDescription f = b.frame;
  f.post.motion_blur.enabled = true;
  if (state.range(0))
    f.view.prev_view_proj =
        f.view.proj * glm::rotate(glm::mat4(1.0f), glm::radians(-2.0f), glm::vec3(0.0f, 1.0f, 0.0f)) * f.view.view;
  b.renderer.render(f, *b.scene);
  std::map<std::string, std::vector<double>> per_pass;
  for (auto _ : state) {
    const render::FrameStats s = b.renderer.render(f, *b.scene);
    double total = 0.0;
    for (const render::PassStats& p : s.passes) {
      const bool post = p.name == "post" || p.name.rfind("motion_", 0) == 0 || p.name == "output";
      if (!post || !p.recorded) continue;
      total += p.gpu_ms;
      per_pass[p.name].push_back(p.gpu_ms);
    }
    state.SetIterationTime(total / 1000.0);
  }
  for (auto& [name, times] : per_pass) {
    std::sort(times.begin(), times.end());
    state.counters[name + "_ms"] = times[times.size() / 2];
  }
}
BENCHMARK(BM_MotionBlur)->ArgName("moving")->DenseRange(0, 1)->UseManualTime()->Iterations(5)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace halogen

BENCHMARK_MAIN();
