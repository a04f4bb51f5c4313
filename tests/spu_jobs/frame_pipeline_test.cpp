// Frame pipelining (PREPARE N+1 while DRAW N): two frames' job graphs in flight at once over
// double-buffered frame data. See docs/spu_jobs.md, "Frame pipelining".
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <vector>

#include "halogen/spu_jobs/spu_jobs.h"
#include "test_config.h"

namespace halogen::jobs {
namespace {

class FramePipelineTest : public ::testing::TestWithParam<std::uint32_t> {};
INSTANTIATE_TEST_SUITE_P(Workers, FramePipelineTest, ::testing::ValuesIn(test::kWorkerCounts),
                         test::worker_count_name);

constexpr std::size_t kItems = 4096;
constexpr int kJobsPerPhase = 8;
constexpr int kFrames = 60;

struct FrameData {
  std::array<int, kItems> items{};
};

struct Pipeline {
  JobScheduler* scheduler;
  std::array<FrameData, 2> buffers;  // frame f uses buffers[f % 2]
  std::array<Counter, 2> prepared;   // PREPARE(f) done
  std::array<Counter, 2> drawn;      // DRAW(f) done
  std::atomic<int> stale_reads{0};   // DRAW(f) saw data that was not frame f's
  std::atomic<int> draws_that_saw_next_prepare{0};
  std::atomic<int> overlap_violations{0};
};

struct PhaseJob {
  Pipeline* pipeline;
  int frame;
  int slice;
};

// PREPARE: fills this frame's buffer slice with the frame number (stands for simulation,
// animation, culling...).
void prepare_job(void* data) {
  const auto& job = *static_cast<PhaseJob*>(data);
  FrameData& buffer = job.pipeline->buffers[static_cast<std::size_t>(job.frame) % 2];
  const std::size_t per = kItems / kJobsPerPhase;
  for (std::size_t i = job.slice * per; i < (job.slice + 1) * per; ++i) buffer.items[i] = job.frame;
}

// DRAW: reads the frame's buffer (stands for command-buffer building). Slice 0 also waits for
// PREPARE(f+1): it can only return if the next frame's graph runs while this one is live.
void draw_job(void* data) {
  const auto& job = *static_cast<PhaseJob*>(data);
  Pipeline& p = *job.pipeline;
  const FrameData& buffer = p.buffers[static_cast<std::size_t>(job.frame) % 2];
  const std::size_t per = kItems / kJobsPerPhase;
  for (std::size_t i = job.slice * per; i < (job.slice + 1) * per; ++i) {
    if (buffer.items[i] != job.frame) p.stale_reads.fetch_add(1);
  }
  if (job.slice == 0 && job.frame + 1 < kFrames) {
    Counter& next = p.prepared[static_cast<std::size_t>(job.frame + 1) % 2];
    if (!p.scheduler->wait(next).ok()) p.overlap_violations.fetch_add(1);
    // PREPARE(f+1)'s output is visible while DRAW(f) is still running.
    const FrameData& next_buffer = p.buffers[static_cast<std::size_t>(job.frame + 1) % 2];
    bool next_ready = true;
    for (std::size_t i = 0; i < kItems; ++i) next_ready = next_ready && next_buffer.items[i] == job.frame + 1;
    if (next_ready) p.draws_that_saw_next_prepare.fetch_add(1);
  }
  // Re-check after the wait: PREPARE(f+1) writes the other buffer, never ours.
  for (std::size_t i = job.slice * per; i < (job.slice + 1) * per; ++i) {
    if (buffer.items[i] != job.frame) p.stale_reads.fetch_add(1);
  }
}

TEST_P(FramePipelineTest, PrepareOfNextFrameOverlapsDrawOfCurrentFrame) {
  JobScheduler scheduler(test::config_with(GetParam()));
  Pipeline p{&scheduler, {}, {}, {}};
  std::array<std::array<PhaseJob, kJobsPerPhase>, 2> prepare_data{};
  std::array<std::array<PhaseJob, kJobsPerPhase>, 2> draw_data{};
  std::array<JobDecl, kJobsPerPhase> decls;

  auto kick = [&](void (*fn)(void*), std::array<PhaseJob, kJobsPerPhase>& data, int frame, Counter& counter) {
    for (int s = 0; s < kJobsPerPhase; ++s) {
      data[static_cast<std::size_t>(s)] = PhaseJob{&p, frame, s};
      decls[static_cast<std::size_t>(s)] = JobDecl{fn, &data[static_cast<std::size_t>(s)]};
    }
    scheduler.run(decls, counter);
  };

  const JobStatus status = scheduler.run_main([&] {
    kick(&prepare_job, prepare_data[0], 0, p.prepared[0]);
    for (int f = 0; f < kFrames; ++f) {
      const std::size_t cur = static_cast<std::size_t>(f) % 2;
      const std::size_t nxt = static_cast<std::size_t>(f + 1) % 2;
      if (!scheduler.wait(p.prepared[cur]).ok()) p.overlap_violations.fetch_add(1);
      if (f + 1 < kFrames) {
        // PREPARE(f+1) may reuse the other buffer once DRAW(f-1) has let go of it...
        if (!scheduler.wait(p.drawn[nxt]).ok()) p.overlap_violations.fetch_add(1);
        kick(&prepare_job, prepare_data[nxt], f + 1, p.prepared[nxt]);
      }
      kick(&draw_job, draw_data[cur], f, p.drawn[cur]);  // ...while DRAW(f) is in flight.
    }
    for (Counter& c : p.drawn) {
      if (!scheduler.wait(c).ok()) p.overlap_violations.fetch_add(1);
    }
  });
  EXPECT_TRUE(status.ok());
  EXPECT_EQ(p.stale_reads.load(), 0);
  EXPECT_EQ(p.overlap_violations.load(), 0);
  // Every DRAW(f) but the last waited inside itself for PREPARE(f+1): the graphs overlapped.
  EXPECT_EQ(p.draws_that_saw_next_prepare.load(), kFrames - 1);
}

}  // namespace
}  // namespace halogen::jobs
