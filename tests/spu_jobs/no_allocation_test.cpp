// Proves the steady-state path allocates nothing: this binary replaces global operator
// new/delete with counting versions, warms a frame up, then counts the frames after it.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "halogen/spu_jobs/spu_jobs.h"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<std::uint64_t> g_allocations{0};

void* counted_alloc(std::size_t size, std::size_t align) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  void* p = align > alignof(std::max_align_t) ? std::aligned_alloc(align, (size + align - 1) / align * align)
                                              : std::malloc(size ? size : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t size) { return counted_alloc(size, 0); }
void* operator new[](std::size_t size) { return counted_alloc(size, 0); }
void* operator new(std::size_t size, std::align_val_t a) { return counted_alloc(size, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t size, std::align_val_t a) { return counted_alloc(size, static_cast<std::size_t>(a)); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try { return counted_alloc(size, 0); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try { return counted_alloc(size, 0); } catch (...) { return nullptr; }
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace halogen::jobs {
namespace {

// A frame's worth of job traffic: a batch under a counter, nested waits, jobs spawning jobs,
// parallel_for and the deterministic reduction. Results land in plain data (no gtest calls
// inside the counted region: they may allocate).
struct FrameResult {
  std::atomic<std::uint64_t> batch{0};
  std::atomic<std::uint64_t> nested{0};
  std::uint64_t reduced = 0;
  std::atomic<bool> all_ok{true};
};

void run_frame(JobScheduler& scheduler, FrameResult& r, std::span<std::uint64_t> partials) {
  auto tiny = [&] { r.batch.fetch_add(1, std::memory_order_relaxed); };
  auto nested = [&] {
    Counter inner;
    std::array<JobDecl, 4> decls;
    decls.fill(job_from(tiny, Priority::High));
    scheduler.run(decls, inner);
    if (!scheduler.wait(inner).ok()) r.all_ok = false;
    r.nested.fetch_add(1, std::memory_order_relaxed);
  };
  const JobStatus status = scheduler.run_main([&] {
    Counter counter;
    std::array<JobDecl, 256> decls;
    decls.fill(job_from(tiny));
    scheduler.run(decls, counter);
    std::array<JobDecl, 32> spawners;
    spawners.fill(job_from(nested, Priority::Low));
    scheduler.run(spawners, counter);
    r.all_ok = r.all_ok && scheduler.wait(counter).ok();
    r.all_ok = r.all_ok && parallel_for(scheduler, 0, 100'000, 1000, [&](std::size_t a, std::size_t b) {
                             r.batch.fetch_add(b - a, std::memory_order_relaxed);
                           }).ok();
    r.all_ok = r.all_ok && parallel_reduce<std::uint64_t>(
                               scheduler, 0, 50'000, 500, partials, 0,
                               [](std::size_t a, std::size_t b) { return std::uint64_t(b - a); },
                               [](std::uint64_t x, std::uint64_t y) { return x + y; }, r.reduced)
                               .ok();
  });
  r.all_ok = r.all_ok && status.ok();
}

class NoAllocationTest : public ::testing::TestWithParam<std::uint32_t> {};
INSTANTIATE_TEST_SUITE_P(Workers, NoAllocationTest, ::testing::Values(1u, 2u, 4u),
                         [](const auto& info) { return std::to_string(info.param) + "_workers"; });

TEST_P(NoAllocationTest, FramesAfterWarmUpAllocateNothing) {
  SchedulerConfig config;
  config.threads = GetParam();
  JobScheduler scheduler(config);
  std::vector<std::uint64_t> partials(chunk_count(0, 50'000, 500));
  for (int warm = 0; warm < 3; ++warm) {
    FrameResult r;
    run_frame(scheduler, r, partials);
  }
  constexpr int kFrames = 50;
  std::array<FrameResult, kFrames> results;
  g_allocations = 0;
  g_counting = true;
  for (FrameResult& r : results) run_frame(scheduler, r, partials);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0u);
  for (const FrameResult& r : results) {
    EXPECT_TRUE(r.all_ok);
    EXPECT_EQ(r.batch.load(), 256u + 32u * 4u + 100'000u);
    EXPECT_EQ(r.nested.load(), 32u);
    EXPECT_EQ(r.reduced, 50'000u);
  }
}

TEST(NoAllocation, CountingAllocatorDetectsAJobThatAllocates) {
  // Guards the test above against counting nothing at all.
  SchedulerConfig config;
  config.threads = 2;
  JobScheduler scheduler(config);
  std::vector<int*> leaked(64, nullptr);
  g_allocations = 0;
  g_counting = true;
  const JobStatus status = scheduler.run_main([&] {
    EXPECT_TRUE(parallel_for(scheduler, 0, leaked.size(), 1, [&](std::size_t a, std::size_t) {
                  leaked[a] = new int(static_cast<int>(a));
                }).ok());
  });
  g_counting = false;
  EXPECT_TRUE(status.ok());
  EXPECT_GE(g_allocations.load(), 64u);
  for (int* p : leaked) delete p;
}

}  // namespace
}  // namespace halogen::jobs
