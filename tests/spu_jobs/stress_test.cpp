// Stress: a million tiny jobs, deep chains of nested waits, hundreds of fibers parked on one
// counter, jobs that spawn jobs, a queue far smaller than the batch, and counters destroyed
// right after their wait returns. Sized to run in seconds.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <thread>
#include <vector>

#include "halogen/spu_jobs/spu_jobs.h"
#include "test_config.h"

namespace halogen::jobs {
namespace {

using test::config_with;

class StressTest : public ::testing::TestWithParam<std::uint32_t> {};
INSTANTIATE_TEST_SUITE_P(Workers, StressTest, ::testing::ValuesIn(test::kWorkerCounts),
                         test::worker_count_name);

// Per-worker scratch indexed by worker_index(): no shared cache line, no atomics.
struct alignas(64) WorkerTally {
  std::uint64_t jobs = 0;
};

struct TinyJobData {
  JobScheduler* scheduler;
  WorkerTally* tallies;
};
void tiny_job(void* data) {
  auto& d = *static_cast<TinyJobData*>(data);
  ++d.tallies[d.scheduler->worker_index()].jobs;
}

TEST_P(StressTest, MillionTinyJobsEachRunExactlyOnce) {
  JobScheduler scheduler(config_with(GetParam()));
  std::vector<WorkerTally> tallies(scheduler.worker_count());
  TinyJobData data{&scheduler, tallies.data()};
  constexpr std::size_t kBatch = 1000;
  constexpr std::size_t kBatches = 1000;
  std::vector<JobDecl> decls(kBatch, JobDecl{&tiny_job, &data});
  const JobStatus status = scheduler.run_main([&] {
    Counter counter;
    // No wait between batches: the 16k-slot queue fills and submitters must yield.
    for (std::size_t b = 0; b < kBatches; ++b) scheduler.run(decls, counter);
    EXPECT_TRUE(scheduler.wait(counter).ok());
  });
  EXPECT_TRUE(status.ok());
  std::uint64_t total = 0;
  for (const WorkerTally& t : tallies) total += t.jobs;
  EXPECT_EQ(total, kBatch * kBatches);
}

struct Chain {
  JobScheduler* scheduler;
  int depth;
  int max_depth;
  std::vector<int>* unwind_order;  // written by one job at a time: each waits for its child
};
void chain_job(void* data) {
  auto& c = *static_cast<Chain*>(data);
  if (c.depth < c.max_depth) {
    Chain child{c.scheduler, c.depth + 1, c.max_depth, c.unwind_order};
    Counter counter;
    c.scheduler->run(JobDecl{&chain_job, &child}, counter);
    if (!c.scheduler->wait(counter).ok()) return;
  }
  c.unwind_order->push_back(c.depth);
}

TEST_P(StressTest, DeeplyNestedWaitsUnwindInOrder) {
  SchedulerConfig config = config_with(GetParam());
  config.small_fibers = 256;  // every level parks one fiber
  JobScheduler scheduler(config);
  constexpr int kDepth = 200;
  for (int repeat = 0; repeat < 5; ++repeat) {
    std::vector<int> order;
    order.reserve(kDepth + 1);
    Chain root{&scheduler, 0, kDepth, &order};
    EXPECT_TRUE(scheduler.run_main(JobDecl{&chain_job, &root}).ok());
    ASSERT_EQ(order.size(), std::size_t{kDepth + 1});
    bool descending = true;
    for (int i = 0; i <= kDepth; ++i) descending = descending && order[i] == kDepth - i;
    EXPECT_TRUE(descending);
  }
}

TEST_P(StressTest, ManyFibersParkedOnOneCounterAllResume) {
  constexpr int kWaiters = 500;
  SchedulerConfig config = config_with(GetParam());
  config.small_fibers = kWaiters + 16;
  JobScheduler scheduler(config);
  Counter gate;
  std::atomic<int> arrived{0};
  std::atomic<int> resumed{0};
  std::atomic<int> arrived_when_gate_ran{-1};
  std::atomic<int> failures{0};
  auto waiter = [&] {
    arrived.fetch_add(1);
    if (!scheduler.wait(gate).ok()) failures.fetch_add(1);
    if (gate.value() != 0) failures.fetch_add(1);
    resumed.fetch_add(1);
  };
  auto opener = [&] { arrived_when_gate_ran = arrived.load(); };
  const JobStatus status = scheduler.run_main([&] {
    Counter waiters;
    std::vector<JobDecl> decls(kWaiters, job_from(waiter, Priority::High));
    // The gate's job is Low: every High waiter is dequeued (and parks) before it runs.
    scheduler.run(job_from(opener, Priority::Low), gate);
    scheduler.run(decls, waiters);
    EXPECT_TRUE(scheduler.wait(waiters).ok());
  });
  EXPECT_TRUE(status.ok());
  EXPECT_EQ(resumed.load(), kWaiters);
  EXPECT_EQ(failures.load(), 0);
  if (GetParam() == 1) {
    EXPECT_EQ(arrived_when_gate_ran.load(), kWaiters);  // all were parked
  }
}

// A 4-ary tree 8 levels deep: 65536 leaves, 87381 jobs. Each node adds its children to the
// shared counter while it is itself still counted, so the counter cannot reach zero early and
// only the root waits (no fiber parks per node: no risk of exhausting the pool).
constexpr int kFanOut = 4;
constexpr int kTreeDepth = 8;

struct TreeNode;
struct Tree {
  JobScheduler* scheduler;
  Counter* all;
  std::vector<TreeNode>* arena;  // sized up front: one slot per node
  std::atomic<std::size_t> next_slot{1};
  std::atomic<std::uint64_t> leaves{0};
  std::atomic<std::uint64_t> nodes_run{0};
};
struct TreeNode {
  Tree* tree;
  int depth;
};

void tree_job(void* data) {
  const TreeNode& self = *static_cast<TreeNode*>(data);
  Tree& tree = *self.tree;
  tree.nodes_run.fetch_add(1, std::memory_order_relaxed);
  if (self.depth == kTreeDepth) {
    tree.leaves.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  const std::size_t first = tree.next_slot.fetch_add(kFanOut, std::memory_order_relaxed);
  std::array<JobDecl, kFanOut> decls;
  for (int i = 0; i < kFanOut; ++i) {
    TreeNode& child = (*tree.arena)[first + static_cast<std::size_t>(i)];
    child = TreeNode{&tree, self.depth + 1};
    decls[static_cast<std::size_t>(i)] = JobDecl{&tree_job, &child};
  }
  tree.scheduler->run(decls, *tree.all);
}

TEST_P(StressTest, JobsThatSpawnJobsCompleteTheWholeTree) {
  // FIFO queues expand the tree breadth first: up to 65536 leaves are queued at once, so the
  // queue must hold them (a full queue only buys time by parking submitters; see docs).
  SchedulerConfig config = config_with(GetParam());
  config.queue_capacity = 1 << 17;
  JobScheduler scheduler(config);
  std::size_t node_count = 0;
  for (std::size_t d = 0, n = 1; d <= kTreeDepth; ++d, n *= kFanOut) node_count += n;
  std::vector<TreeNode> arena(node_count);
  Counter all;
  Tree tree{&scheduler, &all, &arena};
  const JobStatus status = scheduler.run_main([&] {
    arena[0] = TreeNode{&tree, 0};
    scheduler.run(JobDecl{&tree_job, &arena[0]}, all);
    EXPECT_TRUE(scheduler.wait(all).ok());
  });
  EXPECT_TRUE(status.ok());
  EXPECT_EQ(tree.leaves.load(), 65536u);
  EXPECT_EQ(tree.nodes_run.load(), node_count);
  EXPECT_EQ(tree.next_slot.load(), node_count);
}

TEST_P(StressTest, QueueMuchSmallerThanBatchStillRunsEveryJob) {
  SchedulerConfig config = config_with(GetParam());
  config.queue_capacity = 64;
  JobScheduler scheduler(config);
  std::atomic<int> total{0};
  auto job = [&] { total.fetch_add(1, std::memory_order_relaxed); };
  std::vector<JobDecl> decls(100'000, job_from(job));
  const JobStatus status = scheduler.run_main([&] {
    Counter counter;
    scheduler.run(decls, counter);
    EXPECT_TRUE(scheduler.wait(counter).ok());
  });
  EXPECT_TRUE(status.ok());
  EXPECT_EQ(total.load(), 100'000);
}

TEST_P(StressTest, CounterDestroyedRightAfterWaitReturnsIsSafe) {
  // The finishing job may still be inside the counter when the waiter returns; ~Counter must
  // wait for it (ASan would flag the use-after-free otherwise).
  JobScheduler scheduler(config_with(GetParam()));
  std::atomic<int> total{0};
  auto job = [&] { total.fetch_add(1, std::memory_order_relaxed); };
  const int rounds = 20'000 / static_cast<int>(test::kSanitizerSlowdown);
  const JobStatus status = scheduler.run_main([&] {
    for (int i = 0; i < rounds; ++i) {
      Counter counter;  // dies every iteration
      const std::array<JobDecl, 2> decls{job_from(job), job_from(job)};
      scheduler.run(decls, counter);
      EXPECT_TRUE(scheduler.wait(counter).ok());
    }
  });
  EXPECT_TRUE(status.ok());
  EXPECT_EQ(total.load(), 2 * rounds);
}

TEST(StressLifecycle, SchedulersStartAndStopCleanlyWhileWorkersSleep) {
  for (int i = 0; i < 40; ++i) {
    JobScheduler scheduler(config_with(4));
    if (i % 2 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));  // let them sleep
    int ran = 0;
    EXPECT_TRUE(scheduler.run_main([&] { ran = 1; }).ok());
    EXPECT_EQ(ran, 1);
  }
}

TEST(StressSubmit, SeveralExternalThreadsSubmittingAtOnceLoseNoJob) {
  JobScheduler scheduler(config_with(3));
  std::atomic<int> total{0};
  auto job = [&] { total.fetch_add(1, std::memory_order_relaxed); };
  std::vector<JobDecl> decls(5000, job_from(job));
  std::array<Counter, 4> counters;
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) threads.emplace_back([&, t] { scheduler.run(decls, counters[t]); });
  for (auto& t : threads) t.join();
  EXPECT_TRUE(scheduler.run_main([&] {
                for (Counter& c : counters) EXPECT_TRUE(scheduler.wait(c).ok());
              }).ok());
  EXPECT_EQ(total.load(), 20'000);
}

}  // namespace
}  // namespace halogen::jobs
