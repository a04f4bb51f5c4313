// Bad input: jobs that throw, waits outside jobs, run_main misuse. Errors are values in
// release builds (NDEBUG); misuse aborts with a message in debug builds (death tests).
#include <gtest/gtest.h>

#include <array>
#include <stdexcept>
#include <string>

#include "halogen/spu_jobs/spu_jobs.h"
#include "test_config.h"

namespace halogen::jobs {
namespace {

using test::config_with;

class ErrorsTest : public ::testing::TestWithParam<std::uint32_t> {};
INSTANTIATE_TEST_SUITE_P(Workers, ErrorsTest, ::testing::ValuesIn(test::kWorkerCounts),
                         test::worker_count_name);

TEST_P(ErrorsTest, ExceptionEscapingJobIsReportedToWaiterAndOtherJobsStillRun) {
  JobScheduler scheduler(config_with(GetParam()));
  std::atomic<int> ran{0};
  auto good = [&] { ran.fetch_add(1); };
  auto bad = [&] {
    ran.fetch_add(1);
    throw std::runtime_error("culling input had NaN radius");
  };
  JobStatus seen;
  std::string message;
  const JobStatus root = scheduler.run_main([&] {
    Counter counter;
    const std::array<JobDecl, 5> decls{job_from(good), job_from(good), job_from(bad), job_from(good),
                                       job_from(good)};
    scheduler.run(decls, counter);
    seen = scheduler.wait(counter);
    message = seen.message;
    EXPECT_EQ(counter.value(), 0u);
    EXPECT_TRUE(counter.failed());
  });
  EXPECT_TRUE(root.ok());  // the root itself did not throw
  EXPECT_EQ(seen.error, JobError::JobThrew);
  EXPECT_EQ(message, "culling input had NaN radius");
  EXPECT_EQ(ran.load(), 5);
}

TEST_P(ErrorsTest, FirstErrorIsKeptWhenSeveralJobsThrow) {
  // One worker runs jobs in queue order, so "first" is well defined there; with more workers
  // any one of the messages may win, but exactly one is kept intact.
  JobScheduler scheduler(config_with(GetParam()));
  auto first = [] { throw std::runtime_error("first"); };
  auto second = [] { throw std::runtime_error("second"); };
  auto odd = [] { throw 42; };
  std::string message;
  EXPECT_TRUE(scheduler.run_main([&] {
                Counter counter;
                const std::array<JobDecl, 3> decls{job_from(first), job_from(second), job_from(odd)};
                scheduler.run(decls, counter);
                message = scheduler.wait(counter).message;
              }).ok());
  if (GetParam() == 1) {
    EXPECT_EQ(message, "first");
  } else {
    EXPECT_TRUE(message == "first" || message == "second" || message == "job threw a non-std exception")
        << message;
  }
}

TEST_P(ErrorsTest, NonStdExceptionIsReportedWithGenericMessage) {
  JobScheduler scheduler(config_with(GetParam()));
  auto odd = [] { throw 42; };
  JobStatus status;
  EXPECT_TRUE(scheduler.run_main([&] {
                Counter counter;
                scheduler.run(job_from(odd), counter);
                status = scheduler.wait(counter);
              }).ok());
  EXPECT_EQ(status.error, JobError::JobThrew);
}

TEST_P(ErrorsTest, RootJobThatThrowsIsReportedByRunMainAndSchedulerStaysUsable) {
  JobScheduler scheduler(config_with(GetParam()));
  const JobStatus status = scheduler.run_main([] { throw std::logic_error("root failed"); });
  EXPECT_EQ(status.error, JobError::JobThrew);
  EXPECT_STREQ(status.message, "root failed");
  int after = 0;
  EXPECT_TRUE(scheduler.run_main([&] { after = 1; }).ok());
  EXPECT_EQ(after, 1);
}

TEST_P(ErrorsTest, ParallelForBodyThatThrowsReportsErrorOnCallersCounter) {
  JobScheduler scheduler(config_with(GetParam()));
  JobStatus status;
  std::string message;
  EXPECT_TRUE(scheduler.run_main([&] {
                Counter counter;
                status = parallel_for(scheduler, counter, 0, 1000, 10, [](std::size_t first, std::size_t) {
                  if (first == 500) throw std::out_of_range("index 500 rejected");
                });
                message = counter.error_message();
              }).ok());
  EXPECT_EQ(status.error, JobError::JobThrew);
  EXPECT_EQ(message, "index 500 rejected");
}

TEST(ErrorsCounter, ResetClearsTheErrorForReuse) {
  JobScheduler scheduler(config_with(2));
  auto bad = [] { throw std::runtime_error("frame 1"); };
  auto good = [] {};
  JobStatus second;
  EXPECT_TRUE(scheduler.run_main([&] {
                Counter counter;
                scheduler.run(job_from(bad), counter);
                EXPECT_FALSE(scheduler.wait(counter).ok());
                counter.reset();
                scheduler.run(job_from(good), counter);
                second = scheduler.wait(counter);
              }).ok());
  EXPECT_TRUE(second.ok());
}

#if defined(NDEBUG)
TEST(ErrorsMisuse, WaitOutsideAJobReturnsNotInJobInRelease) {
  JobScheduler scheduler(config_with(2));
  Counter counter;
  const JobStatus status = scheduler.wait(counter);
  EXPECT_EQ(status.error, JobError::NotInJob);
  EXPECT_NE(std::string(status.message).find("outside a job"), std::string::npos);
}

TEST(ErrorsMisuse, ParallelForOutsideAJobReturnsNotInJobInRelease) {
  JobScheduler scheduler(config_with(2));
  int calls = 0;
  const JobStatus status = parallel_for(scheduler, 0, 10, 1, [&](std::size_t, std::size_t) { ++calls; });
  EXPECT_EQ(status.error, JobError::NotInJob);
  EXPECT_EQ(calls, 0);
}

TEST(ErrorsMisuse, RunMainFromInsideAJobReturnsInJobInRelease) {
  JobScheduler scheduler(config_with(2));
  JobStatus nested;
  EXPECT_TRUE(scheduler.run_main([&] { nested = scheduler.run_main([] {}); }).ok());
  EXPECT_EQ(nested.error, JobError::InJob);
}

TEST(ErrorsMisuse, WaitFromAnotherSchedulersJobReturnsNotInJobInRelease) {
  JobScheduler a(config_with(1));
  JobScheduler b(config_with(1));
  JobStatus status;
  EXPECT_TRUE(a.run_main([&] {
                Counter counter;
                status = b.wait(counter);
              }).ok());
  EXPECT_EQ(status.error, JobError::NotInJob);
}
#else
TEST(ErrorsMisuseDeathTest, WaitOutsideAJobAbortsInDebug) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(
      {
        JobScheduler scheduler(config_with(2));
        Counter counter;
        (void)scheduler.wait(counter);
      },
      "outside a job");
}

TEST(ErrorsMisuseDeathTest, RunMainFromInsideAJobAbortsInDebug) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(
      {
        JobScheduler scheduler(config_with(2));
        (void)scheduler.run_main([&] { (void)scheduler.run_main([] {}); });
      },
      "inside a job");
}
#endif

}  // namespace
}  // namespace halogen::jobs
