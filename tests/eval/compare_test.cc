#include "safevln/eval/compare.h"

#include <gtest/gtest.h>

#include <cmath>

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

// {"<id>": {"success": v}} for ids 0 .. n-1, v[i] = value(i).
template <typename F>
nlohmann::json SuccessRun(int n, F value) {
  nlohmann::json j = nlohmann::json::object();
  for (int i = 0; i < n; ++i) j[std::to_string(i)] = {{"success", value(i)}};
  return j;
}

TEST(CompareDrops, DropsRatioAndDifferenceAreTheAnalyticValues) {
  const int n = 400;
  const auto all = SuccessRun(n, [](int) { return 1.0; });
  // A loses every 2nd episode to the obstacles, B every 4th: drops 0.5 and 0.25.
  const auto dyn_a = SuccessRun(n, [](int i) { return i % 2 ? 1.0 : 0.0; });
  const auto dyn_b = SuccessRun(n, [](int i) { return i % 4 ? 1.0 : 0.0; });
  const DropComparison d = CompareDrops("success", all, {dyn_a}, all, {dyn_b}, {});
  EXPECT_EQ(d.drops.n, static_cast<size_t>(n));
  EXPECT_DOUBLE_EQ(d.drops.mean_a, 0.5);
  EXPECT_DOUBLE_EQ(d.drops.mean_b, 0.25);
  EXPECT_DOUBLE_EQ(d.drops.diff, -0.25);
  EXPECT_DOUBLE_EQ(d.ratio, 0.5);
  EXPECT_LT(d.ratio_ci_low, 0.5);
  EXPECT_GT(d.ratio_ci_high, 0.5);
  EXPECT_LT(d.ratio_ci_high, 1.0);
  EXPECT_LT(d.drop_a_ci_low, 0.5);
  EXPECT_GT(d.drop_a_ci_high, 0.5);
  EXPECT_LT(d.drops.ci_high, 0);
  EXPECT_LT(d.drops.p_value, 0.001);
}

TEST(CompareDrops, DynamicSeedsAreAveragedPerEpisode) {
  const int n = 100;
  const auto all = SuccessRun(n, [](int) { return 1.0; });
  // Seed 1 loses the even episodes, seed 2 the odd ones: every episode drops by 0.5, so the
  // bootstrap has nothing to resample and the interval collapses onto the value.
  const auto even = SuccessRun(n, [](int i) { return i % 2 ? 1.0 : 0.0; });
  const auto odd = SuccessRun(n, [](int i) { return i % 2 ? 0.0 : 1.0; });
  const DropComparison d = CompareDrops("success", all, {even, odd}, all, {even}, {});
  EXPECT_EQ(d.dynamic_runs_a, 2u);
  EXPECT_EQ(d.dynamic_runs_b, 1u);
  EXPECT_DOUBLE_EQ(d.drops.mean_a, 0.5);
  EXPECT_DOUBLE_EQ(d.drop_a_ci_low, 0.5);
  EXPECT_DOUBLE_EQ(d.drop_a_ci_high, 0.5);
  EXPECT_DOUBLE_EQ(d.drops.mean_b, 0.5);
  EXPECT_EQ(d.drops.p_value, 1.0);
}

TEST(CompareDrops, NoBaselineDropGivesNoRatioAndAnUnboundedInterval) {
  const auto all = SuccessRun(50, [](int) { return 1.0; });
  const auto some = SuccessRun(50, [](int i) { return i % 5 ? 1.0 : 0.0; });
  const DropComparison d = CompareDrops("success", all, {all}, all, {some}, {});
  EXPECT_EQ(d.drops.mean_a, 0.0);
  EXPECT_TRUE(std::isnan(d.ratio));
  EXPECT_TRUE(std::isinf(d.ratio_ci_high));
  EXPECT_TRUE(DropJson(d)["ratio"].is_null());
}

TEST(CompareDrops, UsesSharedEpisodesAndRejectsMissingInput) {
  const auto a = SuccessRun(10, [](int) { return 1.0; });
  const auto dyn = SuccessRun(6, [](int) { return 0.0; });  // ids 0..5 only
  EXPECT_EQ(CompareDrops("success", a, {dyn}, a, {dyn}, {}).drops.n, 6u);
  EXPECT_THROW(CompareDrops("success", a, {}, a, {dyn}, {}), InputError);
  EXPECT_THROW(CompareDrops("spl", a, {dyn}, a, {dyn}, {}), InputError);
  EXPECT_THROW(CompareDrops("success", a, {nlohmann::json{{"x", {{"success", 1}}}}}, a, {dyn}, {}),
               InputError);
}

}  // namespace
}  // namespace safevln
