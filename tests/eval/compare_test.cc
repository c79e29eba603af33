#include "safevln/eval/compare.h"

#include <gtest/gtest.h>

#include "safevln/core/error.h"
#include "safevln/core/rng.h"

namespace safevln {
namespace {

TEST(Compare, IdenticalRunsHaveZeroDifferenceAndPOne) {
  const std::vector<double> a = {0.1, 0.5, 0.2, 0.9};
  const MetricComparison c = ComparePaired("x", a, a, {});
  EXPECT_EQ(c.diff, 0);
  EXPECT_EQ(c.ci_low, 0);
  EXPECT_EQ(c.ci_high, 0);
  EXPECT_EQ(c.p_value, 1);
}

TEST(Compare, ConstantShiftIsSignificantWithTightInterval) {
  Rng rng(1);
  std::vector<double> a(200), b(200);
  for (size_t i = 0; i < a.size(); ++i) {
    a[i] = rng.Uniform();
    b[i] = a[i] - 0.05 + 0.01 * rng.Normal();
  }
  const MetricComparison c = ComparePaired("nc", a, b, {});
  EXPECT_NEAR(c.diff, -0.05, 0.005);
  EXPECT_LT(c.ci_low, c.diff);
  EXPECT_GT(c.ci_high, c.diff);
  EXPECT_LT(c.ci_high, 0);
  EXPECT_LT(c.p_value, 0.001);
}

TEST(Compare, PureNoiseIsNotSignificantMostOfTheTime) {
  int significant = 0;
  for (uint64_t s = 0; s < 40; ++s) {
    Rng rng(s);
    std::vector<double> a(50), b(50);
    for (size_t i = 0; i < a.size(); ++i) {
      a[i] = rng.Normal();
      b[i] = rng.Normal();
    }
    CompareConfig cfg;
    cfg.bootstrap_samples = 500;
    cfg.permutation_samples = 2000;
    significant += ComparePaired("x", a, b, cfg).p_value < 0.05;
  }
  // A level-0.05 test rejects ~2 of 40 null cases; 8 would be very unlikely (binomial tail).
  EXPECT_LE(significant, 8);
}

TEST(Compare, ResultsMatchOnSharedEpisodeIds) {
  nlohmann::json a = {{"1", {{"success", 1.0}, {"scene_id", "s"}}}, {"2", {{"success", 0.0}}}};
  nlohmann::json b = {{"2", {{"success", 1.0}}}, {"3", {{"success", 1.0}}}};
  const auto rows = CompareResults(a, b, {});
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].metric, "success");
  EXPECT_EQ(rows[0].n, 1u);
  EXPECT_EQ(rows[0].diff, 1.0);
  EXPECT_THROW(CompareResults(a, nlohmann::json{{"9", {{"success", 1}}}}, {}), InputError);
}

}  // namespace
}  // namespace safevln
