// spu_jobs benchmarks. Each job-system figure is measured next to its in-run baseline (a plain
// call, a raw fcontext switch, a plain loop) so ratios survive a noisy shared machine.
//   spu_jobs_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//                  --benchmark_out=spu_jobs.json --benchmark_out_format=json
#include <benchmark/benchmark.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string_view>
#include <thread>
#include <vector>

#include <boost/context/detail/fcontext.hpp>

#include "halogen/spu_jobs/spu_jobs.h"
#include "kernels.h"

namespace {

using namespace halogen::jobs;
namespace bc = boost::context::detail;

bool g_pin = false;  // --pin: SchedulerConfig::pin_threads for every scheduler

SchedulerConfig threads(std::int64_t n) {
  SchedulerConfig config;
  config.threads = static_cast<std::uint32_t>(n);
  config.pin_threads = g_pin;
  return config;
}

__attribute__((noinline)) void empty_fn(void* data) { benchmark::DoNotOptimize(data); }

// Baseline for the empty job: the same function called through a pointer.
void BM_PlainCall(benchmark::State& state) {
  void (*volatile fn)(void*) = &empty_fn;
  for (auto _ : state) {
    for (int i = 0; i < 1000; ++i) fn(nullptr);
  }
  state.SetItemsProcessed(state.iterations() * 1000);
}
BENCHMARK(BM_PlainCall)->UseRealTime();

// End-to-end cost of an empty job: submit (batch of 1000) + run + counter, then one wait.
void BM_EmptyJob(benchmark::State& state) {
  JobScheduler scheduler(threads(state.range(0)));
  std::array<JobDecl, 1000> decls;
  decls.fill(JobDecl{&empty_fn, nullptr});
  (void)scheduler.run_main([&] {
    Counter counter;
    for (auto _ : state) {
      scheduler.run(decls, counter);
      (void)scheduler.wait(counter);
    }
  });
  state.SetItemsProcessed(state.iterations() * 1000);
}
BENCHMARK(BM_EmptyJob)->Arg(1)->Arg(2)->ArgName("threads")->UseRealTime();

// Baseline for park/resume: two raw fcontext switches (there and back).
void bounce(bc::transfer_t t) {
  for (;;) t = bc::jump_fcontext(t.fctx, nullptr);
}
void BM_FcontextSwitchPair(benchmark::State& state) {
  std::vector<char> stack(64 * 1024);
  bc::fcontext_t ctx = bc::make_fcontext(stack.data() + stack.size(), stack.size(), &bounce);
  for (auto _ : state) ctx = bc::jump_fcontext(ctx, nullptr).fctx;
}
BENCHMARK(BM_FcontextSwitchPair)->UseRealTime();

// Fiber park/resume: wait() on a counter whose one job has not run yet. With one thread the
// wait always parks; the job then runs on another fiber, its finish() readies the waiter and
// the waiter resumes. One iteration = submit + park + run + resume.
void BM_ParkResume(benchmark::State& state) {
  JobScheduler scheduler(threads(state.range(0)));
  const JobDecl decl{&empty_fn, nullptr};
  (void)scheduler.run_main([&] {
    Counter counter;
    for (auto _ : state) {
      scheduler.run(decl, counter);
      (void)scheduler.wait(counter);
    }
  });
}
BENCHMARK(BM_ParkResume)->Arg(1)->Arg(2)->ArgName("threads")->UseRealTime();

// The physical floor of any cross-thread hand-off on this machine: one atomic bounced between
// two threads (a store seen by the other core and answered). A 2-thread park/resume needs at
// least two such one-way trips (the job to the other worker, the waiter back), so it cannot
// beat twice the one-way figure reported here.
void BM_CoreToCoreRoundTrip(benchmark::State& state) {
  alignas(64) std::atomic<int> flag{0};
  std::atomic<bool> stop{false};
  std::thread peer([&] {
    while (!stop.load(std::memory_order_relaxed)) {
      if (flag.load(std::memory_order_acquire) == 1) flag.store(0, std::memory_order_release);
    }
  });
  for (auto _ : state) {
    flag.store(1, std::memory_order_release);
    while (flag.load(std::memory_order_acquire) != 0) {
    }
  }
  stop.store(true);
  peer.join();
}
BENCHMARK(BM_CoreToCoreRoundTrip)->UseRealTime();

// --- sphere-frustum cull, 1M spheres ----------------------------------------------------------
struct CullScene {
  std::vector<kernels::Sphere> spheres;
  std::vector<std::uint8_t> visible;
  kernels::Frustum frustum;
  CullScene() : spheres(1 << 20), visible(1 << 20) {
    std::uint32_t seed = 1;
    auto rnd = [&] {
      seed = seed * 1664525u + 1013904223u;
      return static_cast<float>(seed >> 8) / 16777216.0f;
    };
    for (auto& s : spheres) s = {rnd() * 400 - 200, rnd() * 400 - 200, rnd() * 400 - 200, rnd() * 4};
    frustum = kernels::frustum_from_matrix(kernels::perspective(1.0f, 16.0f / 9.0f, 0.1f, 300.0f));
  }
};
CullScene& cull_scene() {
  static CullScene scene;
  return scene;
}

// Arg "spheres": 1M is the required case (16 MB, streams from DRAM); 64k (1 MB) stays in
// cache and shows what the split gives when memory bandwidth is not the limit.
void BM_Cull_PlainLoop(benchmark::State& state) {
  CullScene& s = cull_scene();
  const auto n = static_cast<std::size_t>(state.range(0));
  for (auto _ : state) {
    kernels::cull_spheres(s.frustum, std::span(s.spheres).first(n), std::span(s.visible).first(n));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
}
BENCHMARK(BM_Cull_PlainLoop)->Arg(1 << 20)->Arg(1 << 16)->ArgName("spheres")->UseRealTime()->Unit(benchmark::kMicrosecond);

void BM_Cull_ParallelFor(benchmark::State& state) {
  CullScene& s = cull_scene();
  const auto n = static_cast<std::size_t>(state.range(1));
  const std::size_t grain = n / static_cast<std::size_t>(state.range(2));
  JobScheduler scheduler(threads(state.range(0)));
  (void)scheduler.run_main([&] {
    for (auto _ : state) {
      (void)parallel_for(scheduler, 0, n, grain, [&](std::size_t a, std::size_t b) {
        kernels::cull_spheres(s.frustum, std::span(s.spheres).subspan(a, b - a),
                              std::span(s.visible).subspan(a, b - a));
      });
      benchmark::ClobberMemory();
    }
  });
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
}
BENCHMARK(BM_Cull_ParallelFor)
    ->ArgsProduct({{1, 2}, {1 << 20, 1 << 16}, {64}})
    ->Args({2, 1 << 20, 2})
    ->Args({2, 1 << 20, 8})
    ->ArgNames({"threads", "spheres", "chunks"})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

// Hardware reference without the job system: the same cull split in halves over two
// std::threads (thread start included, ~tens of us). If this does not scale, neither can jobs.
void BM_Cull_TwoStdThreads(benchmark::State& state) {
  CullScene& s = cull_scene();
  const std::size_t half = s.spheres.size() / 2;
  for (auto _ : state) {
    std::thread other([&] {
      kernels::cull_spheres(s.frustum, std::span(s.spheres).subspan(half), std::span(s.visible).subspan(half));
    });
    kernels::cull_spheres(s.frustum, std::span(s.spheres).first(half), std::span(s.visible).first(half));
    other.join();
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.spheres.size()));
}
BENCHMARK(BM_Cull_TwoStdThreads)->UseRealTime()->Unit(benchmark::kMicrosecond);

// --- linear-blend skin, 100k vertices, 4 weights, 64-joint mat4 palette -----------------------
struct SkinScene {
  std::vector<kernels::Mat4> palette;
  std::vector<kernels::SkinVertex> in;
  std::vector<kernels::SkinnedVertex> out;
  SkinScene() : palette(64), in(100'000), out(100'000) {
    std::uint32_t seed = 2;
    auto rnd = [&] {
      seed = seed * 1664525u + 1013904223u;
      return static_cast<float>(seed >> 8) / 16777216.0f;
    };
    for (auto& m : palette) {
      for (float& f : m.m) f = rnd() * 0.2f;
      m.m[0] += 1.0f;
      m.m[5] += 1.0f;
      m.m[10] += 1.0f;
      m.m[15] = 1.0f;
    }
    for (auto& v : in) {
      v = {{rnd(), rnd(), rnd()}, {0, 1, 0},
           {std::uint16_t(seed % 64), std::uint16_t((seed >> 6) % 64), std::uint16_t((seed >> 12) % 64),
            std::uint16_t((seed >> 18) % 64)},
           {0.4f, 0.3f, 0.2f, 0.1f}};
      rnd();
    }
  }
};
SkinScene& skin_scene() {
  static SkinScene scene;
  return scene;
}

void BM_Skin_PlainLoop(benchmark::State& state) {
  SkinScene& s = skin_scene();
  for (auto _ : state) {
    kernels::skin_vertices(s.palette, s.in, s.out);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.in.size()));
}
BENCHMARK(BM_Skin_PlainLoop)->UseRealTime()->Unit(benchmark::kMicrosecond);

void BM_Skin_ParallelFor(benchmark::State& state) {
  SkinScene& s = skin_scene();
  JobScheduler scheduler(threads(state.range(0)));
  (void)scheduler.run_main([&] {
    for (auto _ : state) {
      (void)parallel_for(scheduler, 0, s.in.size(), 2048, [&](std::size_t a, std::size_t b) {
        kernels::skin_vertices(s.palette, std::span(s.in).subspan(a, b - a), std::span(s.out).subspan(a, b - a));
      });
      benchmark::ClobberMemory();
    }
  });
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.in.size()));
}
void BM_Skin_TwoStdThreads(benchmark::State& state) {
  SkinScene& s = skin_scene();
  const std::size_t half = s.in.size() / 2;
  for (auto _ : state) {
    std::thread other([&] {
      kernels::skin_vertices(s.palette, std::span(s.in).subspan(half), std::span(s.out).subspan(half));
    });
    kernels::skin_vertices(s.palette, std::span(s.in).first(half), std::span(s.out).first(half));
    other.join();
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.in.size()));
}
BENCHMARK(BM_Skin_TwoStdThreads)->UseRealTime()->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_Skin_ParallelFor)->Arg(1)->Arg(2)->ArgName("threads")->UseRealTime()->Unit(benchmark::kMicrosecond);

// --- side by side: each iteration times the plain loop, then parallel_for, back to back, so a
// load change on the shared machine hits both. Counters: plain_us, parallel_us, speedup.
template <class Plain, class Parallel>
void interleave(benchmark::State& state, JobScheduler& scheduler, Plain&& plain, Parallel&& parallel) {
  using clock = std::chrono::steady_clock;
  double plain_ns = 0;
  double parallel_ns = 0;
  (void)scheduler.run_main([&] {
    for (auto _ : state) {
      const auto t0 = clock::now();
      plain();
      benchmark::ClobberMemory();
      const auto t1 = clock::now();
      parallel();
      benchmark::ClobberMemory();
      const auto t2 = clock::now();
      plain_ns += std::chrono::duration<double, std::nano>(t1 - t0).count();
      parallel_ns += std::chrono::duration<double, std::nano>(t2 - t1).count();
    }
  });
  const auto n = static_cast<double>(state.iterations());
  state.counters["plain_us"] = plain_ns / n / 1e3;
  state.counters["parallel_us"] = parallel_ns / n / 1e3;
  state.counters["speedup"] = plain_ns / parallel_ns;
}

void BM_Cull_SideBySide(benchmark::State& state) {
  CullScene& s = cull_scene();
  JobScheduler scheduler(threads(state.range(0)));
  interleave(
      state, scheduler, [&] { kernels::cull_spheres(s.frustum, s.spheres, s.visible); },
      [&] {
        (void)parallel_for(scheduler, 0, s.spheres.size(), s.spheres.size() / 64, [&](std::size_t a, std::size_t b) {
          kernels::cull_spheres(s.frustum, std::span(s.spheres).subspan(a, b - a),
                                std::span(s.visible).subspan(a, b - a));
        });
      });
}
BENCHMARK(BM_Cull_SideBySide)->Arg(1)->Arg(2)->ArgName("threads")->UseRealTime()->Unit(benchmark::kMicrosecond);

void BM_Skin_SideBySide(benchmark::State& state) {
  SkinScene& s = skin_scene();
  JobScheduler scheduler(threads(state.range(0)));
  interleave(
      state, scheduler, [&] { kernels::skin_vertices(s.palette, s.in, s.out); },
      [&] {
        (void)parallel_for(scheduler, 0, s.in.size(), 2048, [&](std::size_t a, std::size_t b) {
          kernels::skin_vertices(s.palette, std::span(s.in).subspan(a, b - a), std::span(s.out).subspan(a, b - a));
        });
      });
}
BENCHMARK(BM_Skin_SideBySide)->Arg(1)->Arg(2)->ArgName("threads")->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  // --pin is ours (SchedulerConfig::pin_threads); strip it before Google Benchmark parses.
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::string_view(argv[i]) == "--pin") {
      g_pin = true;
    } else {
      argv[kept++] = argv[i];
    }
  }
  argc = kept;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
