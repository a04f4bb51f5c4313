// A lightmapped Cornell box against the ground truth (issue 21, label `ibl`): a box room of
// scene-file boxes (assets/scenes/cornell_boxes.json) (red left wall, green right, white floor, ceiling and back, two white blocks)
// lit by one point light (unshadowed on screen, as the renderer draws a light without a shadow
// list; the bake traces its bounces with shadows), baked as the bake command bakes a level (no direct
// light: the renderer adds it), drawn with its lightmaps, and compared by FLIP with the CPU
// ground truth whose indirect light is path-traced (bake/ground_truth.h, indirect_samples). The
// same room with the ambient term in place of the lightmaps is much further from the truth.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "halogen/bake/baked_level.h"
#include "halogen/bake/ground_truth.h"
#include "halogen/bake/level_bake.h"
#include "halogen/bake/lightmap.h"
#include "halogen/bake/probe_file.h"
#include "halogen/bake/trace_scene.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/image_error.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/scene_description.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/spu_jobs/scheduler.h"
#include "halogen/testing/golden.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::render {
namespace {

namespace fs = std::filesystem;
using testing::VulkanTest;
constexpr uint32_t kW = 160, kH = 120;

// The room (assets/scenes/cornell_boxes.json), copied where its bake files may be written.

struct Room {
  fs::path dir = fs::temp_directory_path() / ("halogen_cornell_" + std::to_string(::getpid()));
  std::string file = (dir / "room.json").string();
  Room() {
    fs::create_directories(dir);
    fs::copy_file(asset_path("scenes/cornell_boxes.json"), file, fs::copy_options::overwrite_existing);
  }
  ~Room() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

// The frame the renderer draws of the room, every part naming its lightmap part (or none).
FrameDescription room_frame(const LoadedScene& scene, const GpuScene& gpu, const LightmapSet* set) {
  FrameDescription f = frame_for_scene(scene, float(kW) / float(kH));
  f.opaque.clear();
  for (std::size_t i = 0; i < scene.asset.instances.size(); ++i) {
    SceneAsset one = scene.asset;
    one.instances = {scene.asset.instances[i]};
    const std::size_t first = f.opaque.size();
    gpu.append_draws(one, glm::mat4(1.0f), f.opaque);
    for (std::size_t p = first; p < f.opaque.size(); ++p) {
      if (!set) continue;
      for (std::size_t k = 0; k < set->parts.size(); ++k)
        if (set->parts[k].instance == i && set->parts[k].primitive == p - first) f.opaque[p].lightmap = int32_t(k);
    }
  }
  return f;
}

TEST_F(VulkanTest, ALightmappedCornellBoxIsWithinAFlipBoundOfTheGroundTruthsIndirectLight) {
  Room room;
  const LoadedScene scene = load_scene_file(room.file);
  // Baked as halogen_bake bakes a level, with fewer paths (the test's time).
  bake::LevelBake lb = bake::prepare_level_bake(room.file, bake::level_probe_settings());
  const bake::TraceScene traced(lb.scene.asset, bake::TraceScene::instance_parts(lb.scene.asset));
  jobs::JobScheduler jobs;
  bake::LightmapSettings lm = bake::level_lightmap_settings();
  lm.texels_per_metre = 12.0f;
  lm.samples = 128;
  lm.parts = lb.lightmap_parts;
  const bake::Lightmap map = bake::bake_lightmap(jobs, traced, lb.lights, lm);
  ASSERT_TRUE(map.complete);
  bake::write_lightmap_files(lb.lightmap_stem, map, bake::lightmap_content_hash(lb.scene.asset, lb.lights, lm), lm);
  const bake::LevelLightmaps loaded = bake::load_level_lightmaps(scene);
  ASSERT_EQ(loaded.state, bake::BakeState::baked) << loaded.message;
  ASSERT_EQ(loaded.set.parts.size(), scene.asset.instances.size());

  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const auto lit = renderer.upload(scene.asset, &loaded.set, LightmapFormat::yuv_bc3);
  const auto plain = renderer.upload(scene.asset);
  const FrameDescription with = room_frame(scene, *lit, &loaded.set);
  for (const DrawPart& p : with.opaque) ASSERT_NE(p.lightmap, kNoLightmap);
  renderer.render(with, *lit);
  const HostImage lightmapped = renderer.read_output();
  renderer.render(room_frame(scene, *plain, nullptr), *plain);
  const HostImage ambient = renderer.read_output();

  bake::GroundTruthSettings gs;
  gs.width = kW;
  gs.height = kH;
  gs.visibility = bake::Visibility::casting_lights;
  gs.samples_per_pixel = 1;  // the pixel centre, as the rasteriser samples
  gs.indirect_samples = 512;
  gs.indirect_bounces = lm.bounces;
  const bake::GroundTruth truth = bake::render_ground_truth(jobs, traced, with, gs);
  ASSERT_TRUE(truth.complete);
  const HostImage reference = truth.display_image();
  const FlipResult a = flip(reference, lightmapped), b = flip(reference, ambient);
  write_image(lightmapped, testing::test_output_dir() + "/cornell_boxes_lightmapped.png");
  write_image(reference, testing::test_output_dir() + "/cornell_boxes_truth.png");
  write_image(ambient, testing::test_output_dir() + "/cornell_boxes_ambient.png");
  std::printf("FLIP against the ground truth: lightmapped mean %.4f (p99 %.4f), ambient mean %.4f (p99 %.4f)\n",
              a.mean, a.p99, b.mean, b.p99);
  // Measured: lightmapped 0.064 (p99 0.31), the ambient term 0.470: the lightmap's noise (128
  // paths a texel) and its texels (12 a metre) against the truth's 512 paths a pixel.
  EXPECT_LT(a.mean, 0.08) << "lightmapped mean FLIP " << a.mean;
  EXPECT_LT(a.mean, 0.25 * b.mean) << "lightmapped " << a.mean << " against ambient " << b.mean;
  const auto r = testing::check_golden("lightmap_cornell_boxes", lightmapped);
  EXPECT_TRUE(r.passed) << r.message;
}

}  // namespace
}  // namespace halogen::render
