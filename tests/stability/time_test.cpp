// Stability, time (docs/STABILITY.md "Time"): a dt spike (a 2-second stall) through the fixed
// timestep, and a simulated 24 hours of 60 Hz ticks through the animation clock, against the
// exact (double, closed-form) answer.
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

// The scripts' random source over a day: 24 h of 60 Hz ticks with eight draws each (41.5
// million), then the last million draws: uniform() in [0, 1), its mean and a 64-bin histogram
// as at the start, and every one of its 53 bits still random (a generator that accumulated
// floats would lose the low bits; xoshiro256** works on integers, so none may).
TEST(StabilityTime, TheScriptsRandomSourceIsAsUniformAfterADayOfDraws) {
  constexpr uint64_t kDraws = 24ull * 3600ull * 60ull * 8ull;
  constexpr uint64_t kSample = 1'000'000;
  scripts::Rng rng;
  rng.seed(0x5eedull);
  for (uint64_t i = 0; i < kDraws - kSample; ++i) rng.next();
  double sum = 0.0;
  std::array<uint64_t, 64> bins{};
  std::array<uint64_t, 53> bit_set{};
  bool in_range = true;
  for (uint64_t i = 0; i < kSample; ++i) {
    const double u = rng.uniform();
    in_range &= u >= 0.0 && u < 1.0;
    sum += u;
    bins[std::min<std::size_t>(63, std::size_t(u * 64.0))] += 1;
    const uint64_t bits = uint64_t(u * 0x1.0p53);  // exact: u has 53 bits
    for (int b = 0; b < 53; ++b) bit_set[b] += (bits >> b) & 1u;
  }
  const double mean = sum / double(kSample);
  double chi2 = 0.0;
  for (uint64_t n : bins) chi2 += (double(n) - kSample / 64.0) * (double(n) - kSample / 64.0) / (kSample / 64.0);
  double worst_bit = 0.0;  // the share of draws with bit b set, farthest from 1/2
  for (uint64_t n : bit_set) worst_bit = std::max(worst_bit, std::abs(double(n) / double(kSample) - 0.5));
  std::printf("random source after %llu draws (24 h at 8 per tick): mean of the next million %.5f (1/2 +- %.5f at 5 "
              "sigma), 64-bin chi-square %.1f (63 degrees of freedom: the 1e-6 tail starts near 132), every bit set in "
              "1/2 +- %.4f of draws\n",
              static_cast<unsigned long long>(kDraws - kSample), mean, 5.0 * 0.288675 / 1000.0, chi2, worst_bit);
  EXPECT_TRUE(in_range);
  EXPECT_NEAR(mean, 0.5, 5.0 * 0.288675 / 1000.0);
  EXPECT_LT(chi2, 132.0);
  EXPECT_LT(worst_bit, 5.0 * 0.5 / 1000.0) << "a bit of uniform() stopped being random";
}

}  // namespace
}  // namespace halogen::gameplay
