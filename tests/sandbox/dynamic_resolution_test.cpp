// Dynamic resolution's controller (sandbox/dynamic_resolution.h), driven by modelled frame
// times: it settles inside its band, stays there, bottoms out when the target is out of reach,
// climbs back when the load lifts, and refuses bad settings by name.
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "halogen/sandbox/dynamic_resolution.h"

namespace halogen::sandbox {
namespace {

// A frame's time: a fixed part plus a part proportional to the pixels (scale squared), with a
// deterministic +-`noise` relative jitter.
struct CostModel {
  double fixed_ms, pixel_ms, noise = 0.0;
  uint32_t state = 1;
  double operator()(float scale) {
    state = state * 1664525u + 1013904223u;
    const double jitter = noise * (2.0 * double(state >> 8) / 16777216.0 - 1.0);
    return (fixed_ms + pixel_ms * double(scale) * double(scale)) * (1.0 + jitter);
  }
};

TEST(DynamicResolution, SettlesWithinItsBandOfTheTargetAndStaysThere) {
  DynamicResolution dr;  // 33 ms, band 15 %
  CostModel cost{5.0, 100.0, 0.05};  // 105 ms at full size: the target needs about half the width
  for (int i = 0; i < 400; ++i) dr.update(cost(dr.scale()));
  const uint32_t changes = dr.changes();
  EXPECT_GE(changes, 2u);
  EXPECT_LT(dr.scale(), 0.75f);
  const double settled = 5.0 + 100.0 * double(dr.scale()) * double(dr.scale());
  EXPECT_NEAR(settled, 33.0, 33.0 * 0.15 + 2.0) << "scale " << dr.scale();
  for (int i = 0; i < 400; ++i) dr.update(cost(dr.scale()));
  EXPECT_EQ(dr.changes(), changes) << "it hunts: the scale moved again inside the band";
}

TEST(DynamicResolution, StopsAtTheSmallestScaleWhenTheTargetIsOutOfReach) {
  DynamicResolution dr;
  CostModel cost{80.0, 200.0};  // above 33 ms even with no pixels
  for (int i = 0; i < 400; ++i) dr.update(cost(dr.scale()));
  EXPECT_EQ(dr.scale(), 0.25f);
  const uint32_t changes = dr.changes();
  for (int i = 0; i < 100; ++i) dr.update(cost(dr.scale()));
  EXPECT_EQ(dr.changes(), changes);
  EXPECT_EQ(dr.scaled(1280), 320u);
  EXPECT_EQ(dr.scaled(40), 16u);  // never below 16 pixels
}

TEST(DynamicResolution, ClimbsBackToTheWindowsSizeWhenTheLoadLifts) {
  DynamicResolution dr;
  CostModel heavy{5.0, 300.0}, light{2.0, 10.0};
  for (int i = 0; i < 300; ++i) dr.update(heavy(dr.scale()));
  EXPECT_LT(dr.scale(), 0.5f);
  for (int i = 0; i < 300; ++i) dr.update(light(dr.scale()));
  EXPECT_EQ(dr.scale(), 1.0f);
}

TEST(DynamicResolution, OffItKeepsTheWindowsSizeAndBadTimesAreIgnored) {
  DynamicResolutionSettings off;
  off.target_ms = 0.0;
  DynamicResolution none(off);
  for (int i = 0; i < 100; ++i) none.update(500.0);
  EXPECT_EQ(none.scale(), 1.0f);
  DynamicResolution dr;
  for (double t : {double(NAN), double(INFINITY), -5.0})
    for (int i = 0; i < 50; ++i) EXPECT_FALSE(dr.update(t));
  EXPECT_EQ(dr.scale(), 1.0f);
  EXPECT_EQ(dr.changes(), 0u);
}

TEST(DynamicResolution, BadSettingsAreRefusedByName) {
  auto error = [](auto edit) {
    DynamicResolutionSettings s;
    edit(s);
    try {
      DynamicResolution dr(s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error([](auto& s) { s.target_ms = -1; }).find("target_ms"), std::string::npos);
  EXPECT_NE(error([](auto& s) { s.target_ms = NAN; }).find("target_ms"), std::string::npos);
  EXPECT_NE(error([](auto& s) { s.min_scale = 0; }).find("min_scale"), std::string::npos);
  EXPECT_NE(error([](auto& s) { s.max_scale = 1.5f; }).find("max_scale"), std::string::npos);
  EXPECT_NE(error([](auto& s) { s.min_scale = 0.8f, s.max_scale = 0.5f; }).find("min_scale"), std::string::npos);
  EXPECT_NE(error([](auto& s) { s.window_frames = 0; }).find("window_frames"), std::string::npos);
  EXPECT_NE(error([](auto& s) { s.band = 1.0; }).find("band"), std::string::npos);
  EXPECT_EQ(error([](auto&) {}), "");
}

}  // namespace
}  // namespace halogen::sandbox
