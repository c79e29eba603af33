#include "safevln/safety/stall_detector.h"

#include <gtest/gtest.h>

#include "safevln/core/error.h"

namespace safevln {
namespace {

TEST(StallDetector, CollidingStepsWithoutGainAndLongStallsTrigger) {
  StallDetector d;
  EXPECT_FALSE(d.Add(true, 2.0f, 1.96f));
  EXPECT_TRUE(d.Add(true, 1.96f, 1.92f));  // 2 colliding steps gaining 0.08 m < 0.1 m
  d.Reset();
  EXPECT_FALSE(d.Add(true, 2.0f, 1.8f));
  EXPECT_FALSE(d.Add(true, 1.8f, 1.6f));  // sliding, but gaining 0.2 m per step
  d.Reset();
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(d.Add(false, 2.0f, 2.0f));
  EXPECT_TRUE(d.Add(false, 2.0f, 2.0f));  // 4 steps without gain
}

TEST(StallDetector, OnlyTheLastWindowCounts) {
  StallDetector d;
  // A collision long ago does not combine with a later one: the window is consecutive steps.
  EXPECT_FALSE(d.Add(true, 3.0f, 2.95f));
  EXPECT_FALSE(d.Add(false, 2.95f, 2.7f));
  EXPECT_FALSE(d.Add(true, 2.7f, 2.66f));
  EXPECT_TRUE(d.Add(true, 2.66f, 2.62f));  // now two in a row gaining 0.04 + 0.04
  // Losing ground and regaining it: 4 steps summing to 0 gain are a stall.
  d.Reset();
  EXPECT_FALSE(d.Add(false, 2.0f, 2.25f));
  EXPECT_FALSE(d.Add(false, 2.25f, 2.0f));
  EXPECT_FALSE(d.Add(false, 2.0f, 2.25f));
  EXPECT_TRUE(d.Add(false, 2.25f, 2.0f));
}

TEST(StallDetector, RejectsBadConfig) {
  StallConfig c;
  c.collision_window = 0;
  EXPECT_THROW(StallDetector{c}, ConfigError);
  c = StallConfig();
  c.min_gain_m = -0.1f;
  EXPECT_THROW(c.Validate(), ConfigError);
}

}  // namespace
}  // namespace safevln
