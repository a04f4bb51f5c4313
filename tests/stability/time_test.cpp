// Stability, time (docs/STABILITY.md "Time"): a dt spike (a 2-second stall) through the fixed
// timestep, and a simulated 24 hours of 60 Hz ticks through the animation clock, against the
// exact (double, closed-form) answer.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include <gtest/gtest.h>

#include "halogen/gameplay/animation.h"
#include "halogen/gameplay/simulation.h"
#include "halogen/scripts/random.h"

namespace halogen::gameplay {
namespace {

// A 2-second stall: at most 8 ticks run at once (the simulation slows down rather than
// spiralling), the interpolation factor stays in [0, 1], and the next ordinary frame runs one
// tick again, with no backlog left to replay.
TEST(StabilityTime, ADtSpikeRunsAtMostEightTicksAndLeavesNoBacklog) {
  FixedTimestep clock;
  for (int i = 0; i < 60; ++i) EXPECT_EQ(clock.advance(1.0 / 60.0), 1u);
  const uint32_t spike = clock.advance(2.0);
  EXPECT_EQ(spike, 8u);
  EXPECT_GE(clock.alpha(), 0.0f);
  EXPECT_LE(clock.alpha(), 1.0f);
  uint32_t after = 0;
  for (int i = 0; i < 60; ++i) after += clock.advance(1.0 / 60.0);
  std::printf("2 s stall: %u ticks at once (%.3f s simulated, %.3f s dropped); the next second: %u ticks\n", spike,
              spike / 60.0, 2.0 - spike / 60.0, after);
  EXPECT_EQ(after, 60u);
  // Absurd frame times (negative, NaN, a day) are clamped like the spike.
  EXPECT_EQ(clock.advance(-5.0), 0u);
  EXPECT_EQ(clock.advance(std::nan("")), 0u);
  EXPECT_EQ(clock.advance(86400.0), 8u);
}

// 24 hours of ticks through Animator's clock (time = clip_time(time + dt * speed) every tick,
// as AnimationSystem runs it, dt the float tick of SimulationTime), for a looping clip whose
// length is not a multiple of the tick, against the exact fmod(n / 60, duration). In float the
// clock drifted 1.45 ms in an hour and 35 ms in a day (two frames); Animator::time is a double
// now (7.7x better), and what remains is float(1/60)'s own representation error.
TEST(StabilityTime, TwentyFourHoursOfTicksKeepTheAnimationClockWithinAFrame) {
  constexpr double kTick = 1.0 / 60.0;
  constexpr uint64_t kTicks = 24ull * 3600ull * 60ull;
  const float duration = 1.3f, speed = 1.0f, dt = float(kTick);
  double t = 0.0;
  float t_float = 0.0f;  // the clock as it was, for the record
  double worst = 0.0, at_hour = 0.0;
  for (uint64_t n = 1; n <= kTicks; ++n) {
    t = clip_time(t + double(dt) * speed, double(duration), true);
    t_float = clip_time(t_float + dt * speed, duration, true);
    if (n % 216000 == 0 || n == kTicks) {  // every hour
      const double exact = std::fmod(double(n) * kTick, double(duration));
      double e = std::abs(double(t) - exact);
      e = std::min(e, double(duration) - e);  // across the loop point
      worst = std::max(worst, e);
      if (n == 216000) at_hour = e;
    }
  }
  const double exact = std::fmod(double(kTicks) * kTick, double(duration));
  auto off = [&](double v) { return std::min(std::abs(v - exact), double(duration) - std::abs(v - exact)); };
  std::printf("animation clock after 24 h of 60 Hz ticks: %.6f s off (%.6f s after 1 h, worst hourly %.6f s); "
              "a float clock: %.6f s off\n",
              off(t), at_hour, worst, off(double(t_float)));
  // Measured: 4.5 ms after 24 h (0.19 ms after 1 h), float(1/60)'s 4.5e-8 relative error (a
  // quarter of a frame); the float clock 35 ms. A double SimulationTime::dt would remove the rest.
  EXPECT_LT(worst, 6e-3);
  EXPECT_GT(off(double(t_float)), 5.0 * worst) << "the float clock was the problem";
  EXPECT_GE(t, 0.0);
  EXPECT_LT(t, double(duration));
}

// The scripts' clock over a day: it is the tick count times the step (ScriptHost; asserted
// exactly by ScriptTimers.TheClockIsTheTickCountTimesTheStepAndDoesNotDrift). The running sum it
// replaced, measured here: how far it drifts from n / 60, and whether that drift puts it on the
// wrong side of a whole second (a timer due then fires a tick late).
TEST(StabilityTime, TheScriptsClockAsARunningSumDriftsAndAsAProductDoesNot) {
  constexpr uint64_t kTicks = 24ull * 3600ull * 60ull;
  const double step = 1.0 / 60.0;
  double sum = 0.0, worst_product = 0.0, at_minute = 0.0, at_hour = 0.0;
  // Whole seconds the sum falls short of by more than the host's timer tolerance (1e-9 s) on
  // their own tick: a timer due then would fire a tick late.
  uint64_t late_seconds = 0;
  for (uint64_t n = 1; n <= kTicks; ++n) {
    sum += step;
    const double product = double(n) * step;
    worst_product = std::max(worst_product, std::abs(product - double(n) / 60.0));
    if (n % 60 == 0 && sum + 1e-9 < double(n / 60)) ++late_seconds;
    if (n == 3600) at_minute = std::abs(sum - 60.0);
    if (n == 216000) at_hour = std::abs(sum - 3600.0);
  }
  const double at_day = std::abs(sum - 86400.0);
  std::printf("scripts' clock: a running sum of 1/60 is %.2e s off after a minute, %.2e after an hour, %.2e after a "
              "day, and short of %llu of the day's 86 400 whole seconds on their tick by more than the timers' 1e-9 s tolerance; tick x step is within %.1e of "
              "n / 60 throughout\n",
              at_minute, at_hour, at_day, static_cast<unsigned long long>(late_seconds), worst_product);
  EXPECT_GT(at_day, 1e-7) << "the running sum was expected to drift";
  EXPECT_GT(late_seconds, 0u) << "the running sum was expected to make some timers late";
  EXPECT_LE(worst_product, 3e-11) << "tick x step must stay within two ulps of n / 60 (an ulp at 86 400 s: 1.5e-11)";
}

// Mean, 64-bin chi-square and the share of draws setting each of uniform()'s 53 bits (the one
// farthest from 1/2) over `count` draws.
struct UniformStats {
  double mean = 0.0, chi2 = 0.0, worst_bit = 0.0;
  bool in_range = true;
};
UniformStats uniform_stats(scripts::Rng& rng, uint64_t count) {
  UniformStats out;
  double sum = 0.0;
  std::array<uint64_t, 64> bins{};
  std::array<uint64_t, 53> bit_set{};
  for (uint64_t i = 0; i < count; ++i) {
    const double u = rng.uniform();
    out.in_range &= u >= 0.0 && u < 1.0;
    sum += u;
    bins[std::min<std::size_t>(63, std::size_t(u * 64.0))] += 1;
    const uint64_t bits = uint64_t(u * 0x1.0p53);  // exact: u has 53 bits
    for (int b = 0; b < 53; ++b) bit_set[b] += (bits >> b) & 1u;
  }
  out.mean = sum / double(count);
  const double expected = double(count) / 64.0;
  for (uint64_t n : bins) out.chi2 += (double(n) - expected) * (double(n) - expected) / expected;
  for (uint64_t n : bit_set) out.worst_bit = std::max(out.worst_bit, std::abs(double(n) / double(count) - 0.5));
  return out;
}

// The scripts' random source over a day: 24 h of 60 Hz ticks with eight draws each (41.5
// million); the first million and the last million against the same bounds: uniform() in
// [0, 1), its mean, a 64-bin histogram, and every one of its 53 bits still random (a generator
// that accumulated floats would lose the low bits; xoshiro256** works on integers).
TEST(StabilityTime, TheScriptsRandomSourceIsAsUniformAfterADayOfDraws) {
  constexpr uint64_t kDraws = 24ull * 3600ull * 60ull * 8ull;
  constexpr uint64_t kSample = 1'000'000;
  scripts::Rng rng;
  rng.seed(0x5eedull);
  const UniformStats first = uniform_stats(rng, kSample);
  for (uint64_t i = 0; i < kDraws - 2 * kSample; ++i) rng.next();
  const UniformStats last = uniform_stats(rng, kSample);
  const double five_sigma = 5.0 * 0.288675 / 1000.0;  // of a mean of a million uniform draws
  std::printf("random source, %llu draws (24 h at 8 per tick): first million mean %.5f, chi-square %.1f, bits 1/2 +- "
              "%.4f; last million mean %.5f, chi-square %.1f, bits 1/2 +- %.4f (5 sigma of the mean %.5f; 63 degrees "
              "of freedom: the 1e-6 tail starts near 132)\n",
              static_cast<unsigned long long>(kDraws), first.mean, first.chi2, first.worst_bit, last.mean, last.chi2,
              last.worst_bit, five_sigma);
  for (const UniformStats* s : {&first, &last}) {
    EXPECT_TRUE(s->in_range);
    EXPECT_NEAR(s->mean, 0.5, five_sigma);
    EXPECT_LT(s->chi2, 132.0);
    EXPECT_LT(s->worst_bit, 5.0 * 0.5 / 1000.0) << "a bit of uniform() is not random";
  }
}

}  // namespace
}  // namespace halogen::gameplay
