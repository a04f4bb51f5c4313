// parallel_for and the deterministic parallel_reduce: coverage of every index, grain edge
// cases, and bit-identical reductions for any worker count.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "halogen/spu_jobs/spu_jobs.h"
#include "test_config.h"

namespace halogen::jobs {
namespace {

using test::config_with;

class ParallelTest : public ::testing::TestWithParam<std::uint32_t> {};
INSTANTIATE_TEST_SUITE_P(Workers, ParallelTest, ::testing::ValuesIn(test::kWorkerCounts),
                         test::worker_count_name);

TEST_P(ParallelTest, ParallelForVisitsEveryIndexExactlyOnce) {
  JobScheduler scheduler(config_with(GetParam()));
  std::vector<std::atomic<int>> hits(100'003);
  const JobStatus status = scheduler.run_main([&] {
    EXPECT_TRUE(parallel_for(scheduler, 0, hits.size(), 1000, [&](std::size_t first, std::size_t last) {
                  for (std::size_t i = first; i < last; ++i) hits[i].fetch_add(1, std::memory_order_relaxed);
                }).ok());
  });
  EXPECT_TRUE(status.ok());
  std::size_t wrong = 0;
  for (auto& h : hits) wrong += h.load() != 1;
  EXPECT_EQ(wrong, 0u);
}

TEST_P(ParallelTest, ParallelForChunksRespectGrainAndBounds) {
  JobScheduler scheduler(config_with(GetParam()));
  std::atomic<std::size_t> bad_chunks{0};
  std::atomic<std::size_t> covered{0};
  const JobStatus status = scheduler.run_main([&] {
    EXPECT_TRUE(parallel_for(scheduler, 10, 1010, 64, [&](std::size_t first, std::size_t last) {
                  const bool aligned = (first - 10) % 64 == 0;
                  const bool sized = last - first == 64 || last == 1010;
                  if (!aligned || !sized || first < 10 || last > 1010) bad_chunks.fetch_add(1);
                  covered.fetch_add(last - first);
                }).ok());
  });
  EXPECT_TRUE(status.ok());
  EXPECT_EQ(bad_chunks.load(), 0u);
  EXPECT_EQ(covered.load(), 1000u);
}

TEST_P(ParallelTest, ParallelForHandlesEmptyRangeZeroGrainAndGrainLargerThanRange) {
  JobScheduler scheduler(config_with(GetParam()));
  int empty_calls = 0;
  std::atomic<std::size_t> zero_grain_items{0};
  std::size_t big_grain_calls = 0;
  const JobStatus status = scheduler.run_main([&] {
    EXPECT_TRUE(parallel_for(scheduler, 5, 5, 16, [&](std::size_t, std::size_t) { ++empty_calls; }).ok());
    EXPECT_TRUE(parallel_for(scheduler, 0, 100, 0, [&](std::size_t f, std::size_t l) {
                  zero_grain_items.fetch_add(l - f);
                }).ok());
    EXPECT_TRUE(parallel_for(scheduler, 0, 7, 1000, [&](std::size_t f, std::size_t l) {
                  big_grain_calls += (f == 0 && l == 7) ? 1 : 100;
                }).ok());
  });
  EXPECT_TRUE(status.ok());
  EXPECT_EQ(empty_calls, 0);
  EXPECT_EQ(zero_grain_items.load(), 100u);
  EXPECT_EQ(big_grain_calls, 1u);
}

TEST_P(ParallelTest, NestedParallelForInsideParallelForCompletes) {
  JobScheduler scheduler(config_with(GetParam()));
  std::atomic<std::size_t> total{0};
  const JobStatus status = scheduler.run_main([&] {
    EXPECT_TRUE(parallel_for(scheduler, 0, 16, 1, [&](std::size_t, std::size_t) {
                  EXPECT_TRUE(parallel_for(scheduler, 0, 1000, 100, [&](std::size_t f, std::size_t l) {
                                total.fetch_add(l - f);
                              }).ok());
                }).ok());
  });
  EXPECT_TRUE(status.ok());
  EXPECT_EQ(total.load(), 16'000u);
}

// Floats: a naive parallel sum would change in the last bits with the split. The chunked
// fixed-order reduction must give the same bits for every worker count.
float reduce_floats(std::uint32_t threads, const std::vector<float>& values, std::size_t grain) {
  JobScheduler scheduler(config_with(threads));
  std::vector<float> partials(chunk_count(0, values.size(), grain));
  float result = -1.0f;
  const JobStatus status = scheduler.run_main([&] {
    EXPECT_TRUE(parallel_reduce<float>(
                    scheduler, 0, values.size(), grain, std::span<float>(partials), 0.0f,
                    [&](std::size_t f, std::size_t l) {
                      float s = 0.0f;
                      for (std::size_t i = f; i < l; ++i) s += values[i];
                      return s;
                    },
                    [](float a, float b) { return a + b; }, result)
                    .ok());
  });
  EXPECT_TRUE(status.ok());
  return result;
}

TEST(ParallelReduce, FloatSumIsBitIdenticalForOneAndManyWorkers) {
  std::vector<float> values(200'000);
  std::uint32_t seed = 12345;
  for (float& v : values) {
    seed = seed * 1664525u + 1013904223u;
    v = static_cast<float>(seed >> 8) * 1e-7f * ((seed & 1) ? 1.0f : -1.0f);
  }
  const float one = reduce_floats(1, values, 997);
  for (std::uint32_t threads : {2u, 3u, 4u, 8u}) {
    for (int repeat = 0; repeat < 3; ++repeat) {
      const float many = reduce_floats(threads, values, 997);
      EXPECT_EQ(std::memcmp(&one, &many, sizeof(float)), 0) << threads << " workers: " << many << " vs " << one;
    }
  }
  // Sanity: the value is the fixed-order chunked sum, computed here serially.
  float expected = 0.0f;
  for (std::size_t c = 0; c < values.size(); c += 997) {
    float s = 0.0f;
    for (std::size_t i = c; i < std::min(values.size(), c + 997); ++i) s += values[i];
    expected += s;
  }
  EXPECT_EQ(std::memcmp(&one, &expected, sizeof(float)), 0);
}

TEST(ParallelReduce, TooFewPartialSlotsIsABadArgumentError) {
  JobScheduler scheduler(config_with(2));
  std::vector<int> partials(3);
  int result = -7;
  JobStatus status;
  EXPECT_TRUE(scheduler.run_main([&] {
                status = parallel_reduce<int>(
                    scheduler, 0, 100, 10, std::span<int>(partials), 0,
                    [](std::size_t f, std::size_t l) { return static_cast<int>(l - f); },
                    [](int a, int b) { return a + b; }, result);
              }).ok());
  EXPECT_EQ(status.error, JobError::BadArgument);
  EXPECT_EQ(result, -7);
}

TEST_P(ParallelTest, ParallelReduceOfIntegersMatchesSerialSum) {
  JobScheduler scheduler(config_with(GetParam()));
  std::vector<std::uint64_t> partials(chunk_count(0, 1'000'000, 4096));
  std::uint64_t result = 0;
  EXPECT_TRUE(scheduler.run_main([&] {
                EXPECT_TRUE(parallel_reduce<std::uint64_t>(
                                scheduler, 0, 1'000'000, 4096, std::span<std::uint64_t>(partials), 0,
                                [](std::size_t f, std::size_t l) {
                                  std::uint64_t s = 0;
                                  for (std::size_t i = f; i < l; ++i) s += i;
                                  return s;
                                },
                                [](std::uint64_t a, std::uint64_t b) { return a + b; }, result)
                                .ok());
              }).ok());
  EXPECT_EQ(result, 999'999ull * 1'000'000ull / 2);
}

}  // namespace
}  // namespace halogen::jobs
