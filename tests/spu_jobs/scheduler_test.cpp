// Core behaviour of JobScheduler: batches under a counter, waits that park fibers, priorities,
// worker indices and stack sizes.
#include <gtest/gtest.h>

#include <sched.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <thread>
#include <vector>

#include "halogen/spu_jobs/spu_jobs.h"
#include "test_config.h"

namespace halogen::jobs {
namespace {

using test::config_with;

class SchedulerTest : public ::testing::TestWithParam<std::uint32_t> {};
INSTANTIATE_TEST_SUITE_P(Workers, SchedulerTest, ::testing::ValuesIn(test::kWorkerCounts),
                         test::worker_count_name);

struct AddOne {
  std::atomic<int>* total;
};
void add_one(void* data) { static_cast<AddOne*>(data)->total->fetch_add(1); }

TEST_P(SchedulerTest, BatchRunsEveryJobAndCounterDropsToZero) {
  JobScheduler scheduler(config_with(GetParam()));
  std::atomic<int> total{0};
  AddOne data{&total};
  std::array<JobDecl, 64> decls;
  decls.fill(JobDecl{&add_one, &data});
  std::uint64_t value_after_wait = 99;
  const JobStatus status = scheduler.run_main([&] {
    Counter counter;
    scheduler.run(decls, counter);
    EXPECT_TRUE(scheduler.wait(counter).ok());
    value_after_wait = counter.value();
  });
  EXPECT_TRUE(status.ok());
  EXPECT_EQ(total.load(), 64);
  EXPECT_EQ(value_after_wait, 0u);
}

TEST_P(SchedulerTest, WaitWithTargetResumesWhileOtherJobsAreStillPending) {
  // G (the only job under `gate`) submits work = {B, C, A} and waits for work <= 2. B and C
  // wait on `gate`, which G itself holds up, so G must resume after A alone has finished,
  // with B and C provably still pending: it has to see exactly 2.
  JobScheduler scheduler(config_with(GetParam()));
  Counter work;
  Counter gate;
  std::atomic<std::uint64_t> value_seen_by_gate{99};
  std::atomic<int> finished{0};
  auto quick = [&] { finished.fetch_add(1); };
  auto gated = [&] {
    (void)scheduler.wait(gate);
    finished.fetch_add(1);
  };
  auto gate_job = [&] {
    const std::array<JobDecl, 3> decls{job_from(gated), job_from(gated), job_from(quick)};
    scheduler.run(decls, work);
    EXPECT_TRUE(scheduler.wait(work, 2).ok());
    value_seen_by_gate = work.value();
  };
  const JobStatus status = scheduler.run_main([&] {
    scheduler.run(job_from(gate_job), gate);
    EXPECT_TRUE(scheduler.wait(gate).ok());
    EXPECT_TRUE(scheduler.wait(work).ok());
  });
  EXPECT_TRUE(status.ok());
  EXPECT_EQ(value_seen_by_gate.load(), 2u);
  EXPECT_EQ(finished.load(), 3);
}

TEST(SchedulerPriority, SingleWorkerRunsHighBeforeNormalBeforeLow) {
  JobScheduler scheduler(config_with(1));
  std::vector<int> order;
  order.reserve(9);
  auto low = [&] { order.push_back(2); };
  auto normal = [&] { order.push_back(1); };
  auto high = [&] { order.push_back(0); };
  const JobStatus status = scheduler.run_main([&] {
    Counter counter;
    // Queued low first: only the priority can put high in front.
    const std::array<JobDecl, 9> decls{
        job_from(low, Priority::Low),       job_from(normal, Priority::Normal),
        job_from(high, Priority::High),     job_from(low, Priority::Low),
        job_from(normal, Priority::Normal), job_from(high, Priority::High),
        job_from(low, Priority::Low),       job_from(normal, Priority::Normal),
        job_from(high, Priority::High)};
    scheduler.run(decls, counter);
    EXPECT_TRUE(scheduler.wait(counter).ok());
  });
  EXPECT_TRUE(status.ok());
  EXPECT_EQ(order, (std::vector<int>{0, 0, 0, 1, 1, 1, 2, 2, 2}));
}

TEST_P(SchedulerTest, WorkerIndexIsBelowWorkerCountAndMainThreadIsWorkerZero) {
  JobScheduler scheduler(config_with(GetParam()));
  EXPECT_EQ(scheduler.worker_count(), GetParam());
  EXPECT_EQ(scheduler.worker_index(), kNotAWorker);
  std::atomic<std::uint32_t> max_index{0};
  std::atomic<bool> any_bad{false};
  std::uint32_t root_index_after_run_main = 0;
  auto record = [&] {
    const std::uint32_t index = scheduler.worker_index();
    if (index >= scheduler.worker_count()) any_bad = true;
    std::uint32_t seen = max_index.load();
    while (index > seen && !max_index.compare_exchange_weak(seen, index)) {
    }
  };
  const JobStatus status = scheduler.run_main([&] {
    Counter counter;
    std::vector<JobDecl> decls(256, job_from(record));
    scheduler.run(decls, counter);
    EXPECT_TRUE(scheduler.wait(counter).ok());
  });
  std::thread::id main_id = std::this_thread::get_id();
  std::thread::id root_thread;
  auto root_only = [&] {
    root_thread = std::this_thread::get_id();
    root_index_after_run_main = scheduler.worker_index();
  };
  // With one thread the root can only run on the main thread, as worker 0.
  if (GetParam() == 1) {
    EXPECT_TRUE(scheduler.run_main(root_only).ok());
    EXPECT_EQ(root_thread, main_id);
    EXPECT_EQ(root_index_after_run_main, 0u);
  }
  EXPECT_TRUE(status.ok());
  EXPECT_FALSE(any_bad.load());
  EXPECT_EQ(scheduler.worker_index(), kNotAWorker);
}

TEST_P(SchedulerTest, InJobIsTrueOnlyInsideJobs) {
  JobScheduler scheduler(config_with(GetParam()));
  EXPECT_FALSE(scheduler.in_job());
  bool inside = false;
  EXPECT_TRUE(scheduler.run_main([&] { inside = scheduler.in_job(); }).ok());
  EXPECT_TRUE(inside);
  EXPECT_FALSE(scheduler.in_job());
}

// Touches ~200 KiB of stack: only fits on a Large fiber (512 KiB) and would hit the guard
// page of a Small one (64 KiB).
std::uint32_t deep_stack_use() {
  volatile std::uint8_t buffer[200 * 1024];
  for (std::size_t i = 0; i < sizeof(buffer); i += 512) buffer[i] = static_cast<std::uint8_t>(1 + i / 512);
  std::uint32_t sum = 0;
  for (std::size_t i = 0; i < sizeof(buffer); i += 512) sum += buffer[i];
  return sum;
}

TEST_P(SchedulerTest, LargeStackJobsRunOnLargeFibers) {
  JobScheduler scheduler(config_with(GetParam()));
  std::atomic<std::uint32_t> sums{0};
  auto deep = [&] { sums.fetch_add(deep_stack_use() != 0 ? 1 : 0); };
  const JobStatus status = scheduler.run_main([&] {
    Counter counter;
    std::array<JobDecl, 8> decls;
    decls.fill(job_from(deep, Priority::Normal, StackSize::Large));
    scheduler.run(decls, counter);
    EXPECT_TRUE(scheduler.wait(counter).ok());
  });
  EXPECT_TRUE(status.ok());
  EXPECT_EQ(sums.load(), 8u);
}

TEST(SchedulerStackDeathTest, OverflowingASmallFiberHitsItsGuardPage) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  // 200 KiB on a 16 KiB stack (64 KiB at most once scaled for sanitizers): must die at the
  // guard page rather than silently scribble over a neighbouring stack.
  EXPECT_DEATH(
      {
        SchedulerConfig config = config_with(1);
        config.small_stack_bytes = 16 * 1024;
        JobScheduler scheduler(config);
        (void)scheduler.run_main(JobDecl{[](void*) {
                                           std::printf("%u\n", deep_stack_use());
                                         },
                                         nullptr, Priority::Normal, StackSize::Small});
      },
      "");
}

TEST_P(SchedulerTest, RunMainCanBeCalledRepeatedly) {
  JobScheduler scheduler(config_with(GetParam()));
  int runs = 0;
  for (int i = 0; i < 50; ++i) {
    EXPECT_TRUE(scheduler.run_main([&] { ++runs; }).ok());
  }
  EXPECT_EQ(runs, 50);
}

TEST(SchedulerPinning, PinnedWorkersRunJobsAndRunMainRestoresCallerAffinity) {
  cpu_set_t before;
  ASSERT_EQ(sched_getaffinity(0, sizeof(before), &before), 0);
  SchedulerConfig config = config_with(2);
  config.pin_threads = true;
  JobScheduler scheduler(config);
  std::atomic<int> total{0};
  int cpus_inside = 0;
  const JobStatus status = scheduler.run_main([&] {
    cpu_set_t inside;
    if (scheduler.worker_index() == 0 && sched_getaffinity(0, sizeof(inside), &inside) == 0) {
      cpus_inside = CPU_COUNT(&inside);
    }
    EXPECT_TRUE(parallel_for(scheduler, 0, 1000, 10, [&](std::size_t a, std::size_t b) {
                  total.fetch_add(static_cast<int>(b - a));
                }).ok());
  });
  cpu_set_t after;
  ASSERT_EQ(sched_getaffinity(0, sizeof(after), &after), 0);
  EXPECT_TRUE(status.ok());
  EXPECT_EQ(total.load(), 1000);
  EXPECT_TRUE(CPU_EQUAL(&before, &after));
  if (CPU_COUNT(&before) > 1 && cpus_inside != 0) {
    EXPECT_EQ(cpus_inside, 1);  // the root ran on the main thread, pinned
  }
}

TEST(SchedulerSubmit, JobsSubmittedFromOutsideRunOnBackgroundWorkers) {
  JobScheduler scheduler(config_with(2));
  std::atomic<int> total{0};
  AddOne data{&total};
  Counter counter;
  std::array<JobDecl, 32> decls;
  decls.fill(JobDecl{&add_one, &data});
  scheduler.run(decls, counter);
  for (int spins = 0; counter.value() != 0 && spins < 10'000'000; ++spins) std::this_thread::yield();
  EXPECT_EQ(counter.value(), 0u);
  EXPECT_EQ(total.load(), 32);
}

}  // namespace
}  // namespace halogen::jobs
