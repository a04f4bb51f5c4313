// Frames in flight (RendererDesc::frames_in_flight, DeferredRenderer::submit/finish): a sequence
// of frames gives the same images and statistics with 1, 2 and 3 frames in flight; a frame's
// capture is its own even when later frames were submitted before it was read; tickets are
// redeemed once; retire() keeps an object alive until the frames submitted before it finish.
// All under the validation layer (and its synchronization checks in the `sync` label's run).
#include <gtest/gtest.h>

#include "halogen/render/deferred_renderer.h"
#include "halogen/render/draw_tree.h"
#include "halogen/render/error.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::render {
namespace {

constexpr uint32_t kW = 96, kH = 64;

// A box on a floor, a sun and local lights (one casting a shadow): every pass of the talk's
// method has work.
struct Scene {
  SceneAsset asset;
  Scene() {
    MaterialAsset grey;
    grey.base_color = glm::vec4(0.7f, 0.7f, 0.7f, 1.0f);
    const uint32_t m = add_material(asset, grey);
    add_box(asset, glm::vec3(0.5f), glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.5f, 0.0f)), m);
    add_box(asset, glm::vec3(3.0f, 0.05f, 3.0f), glm::mat4(1.0f), m);
  }
  // Frame k of a short sequence: the camera turns and the lights move and change colour.
  FrameDescription frame(uint32_t k) const {
    FrameDescription f;
    const float a = 0.4f * float(k);
    f.view = frame_bounds(glm::vec3(-3.0f, 0.0f, -3.0f), glm::vec3(3.0f, 1.0f, 3.0f),
                          glm::vec3(std::sin(a), 0.8f, std::cos(a)), 0.9f, float(kW) / kH);
    f.ambient = glm::vec3(0.05f);
    append_asset_draws(asset, glm::mat4(1.0f), f.opaque);
    DirectionalLight sun;
    sun.direction = glm::normalize(glm::vec3(0.3f, -1.0f, 0.2f));
    sun.intensity = 0.5f;
    f.suns.push_back(sun);
    for (uint32_t i = 0; i < 3; ++i) {
      LocalLight l;
      l.position = glm::vec3(1.5f * std::cos(a + 2.0f * float(i)), 0.8f, 1.5f * std::sin(a + 2.0f * float(i)));
      l.radius = 2.5f;
      l.color = glm::vec3(i == 0 ? 1.0f : 0.2f, i == 1 ? 1.0f : 0.2f, i == 2 ? 1.0f : 0.2f + 0.1f * float(k));
      l.intensity = 2.0f;
      f.lights.push_back(l);
    }
    return f;
  }
};

using FramesInFlight = testing::VulkanTest;

RendererDesc small(uint32_t in_flight = 2) {
  RendererDesc desc;
  desc.width = kW;
  desc.height = kH;
  desc.frames_in_flight = in_flight;
  return desc;
}

// Renders kFrames frames through submit(), redeeming each ticket only after the next frame was
// submitted (the sandbox's loop), and returns every frame's result.
std::vector<FrameResult> run_sequence(const Context& ctx, const PipelineCache& cache, uint32_t in_flight) {
  constexpr uint32_t kFrames = 6;
  DeferredRenderer renderer(ctx, cache, small(in_flight));
  const Scene scene;
  const auto gpu = renderer.upload(scene.asset);
  Capture capture;
  capture.output = true;
  capture.gbuffer[3] = true;
  capture.depth = true;
  std::vector<FrameResult> results;
  FrameTicket previous;
  for (uint32_t k = 0; k < kFrames; ++k) {
    FrameDescription f = scene.frame(k);
    const FrameTicket ticket = renderer.submit(f, *gpu, capture);
    f = FrameDescription{};  // the renderer must not read it after submit()
    if (previous.serial) results.push_back(renderer.finish(previous));
    previous = ticket;
  }
  results.push_back(renderer.finish(previous));
  return results;
}

TEST_F(FramesInFlight, OneTwoAndThreeFramesInFlightGiveTheSameImagesAndStatistics) {
  PipelineCache cache(context(), "");
  const std::vector<FrameResult> one = run_sequence(context(), cache, 1);
  for (uint32_t n : {2u, 3u}) {
    const std::vector<FrameResult> many = run_sequence(context(), cache, n);
    ASSERT_EQ(many.size(), one.size());
    for (std::size_t k = 0; k < one.size(); ++k) {
      SCOPED_TRACE("frame " + std::to_string(k) + ", " + std::to_string(n) + " in flight");
      EXPECT_EQ(many[k].serial, k + 1);
      ASSERT_FALSE(one[k].output.empty());
      EXPECT_EQ(many[k].output.pixels, one[k].output.pixels);
      EXPECT_EQ(many[k].gbuffer[3].pixels, one[k].gbuffer[3].pixels);
      EXPECT_EQ(many[k].depth, one[k].depth);
      ASSERT_EQ(many[k].stats.lights.size(), one[k].stats.lights.size());
      for (std::size_t l = 0; l < one[k].stats.lights.size(); ++l)
        EXPECT_EQ(many[k].stats.lights[l].lit_pixels, one[k].stats.lights[l].lit_pixels);
      EXPECT_EQ(many[k].stats.sun_marked_pixels, one[k].stats.sun_marked_pixels);
      EXPECT_EQ(many[k].stats.passes.size(), one[k].stats.passes.size());
    }
  }
  // The sequence moves: consecutive frames differ (a capture of "the last output" would not).
  EXPECT_NE(one[0].output.pixels, one[1].output.pixels);
  // Every light lit something and was counted by its query in its own frame.
  for (const FrameResult& r : one)
    for (const LightStats& l : r.stats.lights) EXPECT_GT(l.lit_pixels, 0u);
}

// What the stats call recorded is what the device ran: a recorded pass's timestamps were
// written, a culled pass's were not (its queries stay unavailable).
TEST_F(FramesInFlight, CulledPassesLeaveNoTimestampsOnTheDevice) {
  if (!context().info().timestamps) GTEST_SKIP() << "no timestamps on this device";
  PipelineCache cache(context(), "");
  const std::vector<FrameResult> frames = run_sequence(context(), cache, 2);
  uint32_t culled = 0;
  for (const PassStats& p : frames.back().stats.passes) {
    EXPECT_EQ(p.timed, p.recorded) << p.name << " (" << p.culled << ")";
    culled += p.recorded ? 0 : 1;
  }
  EXPECT_GT(culled, 0u);  // the frame has no decals, weapon or tiled lights: some passes were culled
}

TEST_F(FramesInFlight, AFramesCaptureIsItsOwnWhenLaterFramesWereSubmittedFirst) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, small(3));
  const Scene scene;
  const auto gpu = renderer.upload(scene.asset);
  Capture capture;
  capture.output = true;
  // Alone, through the synchronous path: the reference images.
  renderer.render(scene.frame(0), *gpu);
  const HostImage first = renderer.read_output();
  renderer.render(scene.frame(3), *gpu);
  const HostImage second = renderer.read_output();
  ASSERT_NE(first.pixels, second.pixels);
  // Both submitted, then redeemed newest first.
  const FrameTicket a = renderer.submit(scene.frame(0), *gpu, capture);
  const FrameTicket b = renderer.submit(scene.frame(3), *gpu, capture);
  EXPECT_EQ(renderer.finish(b).output.pixels, second.pixels);
  EXPECT_EQ(renderer.finish(a).output.pixels, first.pixels);
  // A frame that asked for nothing copies nothing.
  EXPECT_TRUE(renderer.finish(renderer.submit(scene.frame(1), *gpu)).output.empty());
}

TEST_F(FramesInFlight, ATicketIsRedeemedOnceAndUnknownOnesAreRefused) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, small());
  const Scene scene;
  const auto gpu = renderer.upload(scene.asset);
  const FrameTicket t = renderer.submit(scene.frame(0), *gpu);
  EXPECT_EQ(renderer.finish(t).serial, t.serial);
  EXPECT_THROW(renderer.finish(t), Error);
  EXPECT_THROW(renderer.finish(FrameTicket{}), Error);
  EXPECT_THROW(renderer.finish(FrameTicket{t.serial + 5}), Error);
  // Results nobody asked for are kept for the newest kMaxUnclaimedResults frames only.
  std::vector<FrameTicket> tickets;
  for (std::size_t i = 0; i < DeferredRenderer::kMaxUnclaimedResults + 3; ++i)
    tickets.push_back(renderer.submit(scene.frame(0), *gpu));
  renderer.wait_idle();
  EXPECT_THROW(renderer.finish(tickets.front()), Error);
  EXPECT_EQ(renderer.finish(tickets.back()).serial, tickets.back().serial);
}

TEST_F(FramesInFlight, RetireKeepsAnObjectUntilTheFramesBeforeItFinish) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, small());
  const Scene scene;
  auto gpu = std::shared_ptr<GpuScene>(renderer.upload(scene.asset));
  std::weak_ptr<GpuScene> watch = gpu;
  const FrameTicket t = renderer.submit(scene.frame(0), *gpu);
  renderer.retire(std::move(gpu));
  EXPECT_FALSE(watch.expired());  // the frame that draws it has not been waited for
  renderer.finish(t);
  EXPECT_TRUE(watch.expired());
}

TEST_F(FramesInFlight, AnAbsurdCountIsRefusedByName) {
  PipelineCache cache(context(), "");
  for (uint32_t n : {0u, kMaxFramesInFlight + 1}) {
    try {
      DeferredRenderer renderer(context(), cache, small(n));
      ADD_FAILURE() << n << " frames in flight accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("frames in flight"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace halogen::render
