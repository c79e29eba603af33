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
    cfg.bootstrap_samples = kMinResamples;
    cfg.permutation_samples = 2000;
    significant += ComparePaired("x", a, b, cfg).p_value < 0.05;
  }
  // A level-0.05 test rejects ~2 of 40 null cases; 8 would be very unlikely (binomial tail).
  EXPECT_LE(significant, 8);
}

// The InputError's "<file>|<field>" of `call`, or "no error".
template <typename F>
std::string ErrorOf(F call) {
  try {
    call();
  } catch (const InputError& e) {
    return e.file() + "|" + e.field();
  }
  return "no error";
}

TEST(Compare, RunsOnDifferentEpisodeSetsAreRefusedUnlessTheCommonSubsetIsAsked) {
  const NamedResults a{
      "a.json",
      {{"1", {{"success", 1.0}, {"scene_id", "s"}}}, {"2", {{"success", 0.0}, {"scene_id", "s"}}}}};
  const NamedResults b{"b.json", {{"2", {{"success", 1.0}}}, {"3", {{"success", 1.0}}}}};
  EXPECT_EQ(ErrorOf([&] { CompareResults(a, b, {}); }), "b.json|episode ids");
  CompareConfig subset;
  subset.common_subset = true;
  const auto rows = CompareResults(a, b, subset);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].metric, "success");
  EXPECT_EQ(rows[0].n, 1u);
  EXPECT_EQ(rows[0].diff, 1.0);
  const EpisodeOverlap o = CountOverlap(a.results, b.results);
  EXPECT_EQ(o.in_a, 2u);
  EXPECT_EQ(o.in_b, 2u);
  EXPECT_EQ(o.shared, 1u);
  const NamedResults none{"c.json", {{"9", {{"success", 1}}}}};
  EXPECT_EQ(ErrorOf([&] { CompareResults(a, none, subset); }), "c.json|episode ids");
}

TEST(Compare, TheSameIdOnAnotherSceneOrInstructionIsAnotherEpisode) {
  auto run = [](const std::string& name, const std::string& scene, const std::string& text) {
    nlohmann::json j;
    for (const char* id : {"4", "7"}) {
      j[id] = {{"success", 1.0}, {"scene_id", scene}, {"instruction_text", text}};
    }
    return NamedResults{name, j};
  };
  const NamedResults a = run("a.json", "scenes/h0/h0.ply", "go left");
  CompareConfig subset;
  subset.common_subset = true;  // no way around it
  EXPECT_EQ(
      ErrorOf([&] { CompareResults(a, run("b.json", "scenes/h1/h1.ply", "go left"), subset); }),
      "b.json|episode 4.scene_id");
  EXPECT_EQ(ErrorOf([&] { CompareResults(a, run("b.json", "scenes/h0/h0.ply", "go up"), {}); }),
            "b.json|episode 4.instruction_text");
  EXPECT_EQ(CompareResults(a, run("b.json", "scenes/h0/h0.ply", "go left"), {})[0].n, 2u);
  NamedResults old_format = a;  // results written before instruction_text was recorded
  for (auto& [id, rec] : old_format.results.items()) rec.erase("instruction_text");
  EXPECT_EQ(CompareResults(a, old_format, {})[0].n, 2u);
}

TEST(Compare, AnAggregateFileOrNonNumericValueIsRefusedNamingFileEpisodeAndField) {
  const NamedResults a{"a.json", {{"1", {{"success", 1.0}}}, {"2", {{"success", 0.0}}}}};
  const NamedResults metrics{"metrics.json",
                             {{"name", "oracle"},
                              {"episodes", 2},
                              {"aggregate", {{"success", 0.5}}},
                              {"meta", nlohmann::json::object()}}};
  EXPECT_EQ(ErrorOf([&] { CompareResults(a, metrics, {}); }), "metrics.json|aggregate");
  NamedResults text = a;
  text.results["2"]["success"] = "yes";
  EXPECT_EQ(ErrorOf([&] { CompareResults(a, text, {}); }), "a.json|episode 2.success");
  EXPECT_EQ(ErrorOf([&] { CompareResults(text, a, {}); }), "a.json|episode 2.success");
  // A null (NaN) leaves that episode out of the metric; in the first episode it no longer
  // drops the metric's row.
  NamedResults nan_first = a;
  nan_first.results["1"]["success"] = nullptr;
  const auto rows = CompareResults(nan_first, a, {});
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].n, 1u);
  EXPECT_EQ(ErrorOf([&] {
              CompareResults(a, NamedResults{"e.json", nlohmann::json::object()}, {});
            }),
            "e.json|results");
}

TEST(Compare, TooFewResamplesAreRefused) {
  CompareConfig c;
  c.permutation_samples = 0;  // gave p = 1 for every metric
  EXPECT_THROW(c.Validate(), ConfigError);
  c.permutation_samples = kMinResamples;
  c.bootstrap_samples = kMinResamples - 1;
  EXPECT_THROW(c.Validate(), ConfigError);
  c.bootstrap_samples = kMinResamples;
  EXPECT_NO_THROW(c.Validate());
}

// {"<id>": {"success": v}} for ids 0 .. n-1, v[i] = value(i), named `name`.
template <typename F>
NamedResults SuccessRun(const std::string& name, int n, F value) {
  nlohmann::json j = nlohmann::json::object();
  for (int i = 0; i < n; ++i) j[std::to_string(i)] = {{"success", value(i)}};
  return {name, j};
}

// Two runs a side, opposite in every episode: each side's per-episode mean is constant, so
// the paired difference is exact and its interval collapses onto it; one run alone is noisy.
TEST(ComparePairedMeans, PairsThePerEpisodeMeansOverEachSidesRuns) {
  const int n = 200;
  const auto a1 = SuccessRun("a1", n, [](int i) { return i % 2 ? 1.0 : 0.0; });
  const auto a2 = SuccessRun("a2", n, [](int i) { return i % 2 ? 0.0 : 1.0; });
  const auto b1 = SuccessRun("b1", n, [](int i) { return i % 2 ? 0.5 : 0.25; });
  const auto b2 = SuccessRun("b2", n, [](int i) { return i % 2 ? 0.25 : 0.5; });
  const MetricComparison m = ComparePairedMeans("success", {a1, a2}, {b1, b2}, {});
  EXPECT_EQ(m.n, static_cast<size_t>(n));
  EXPECT_DOUBLE_EQ(m.mean_a, 0.5);
  EXPECT_DOUBLE_EQ(m.mean_b, 0.375);
  EXPECT_DOUBLE_EQ(m.diff, -0.125);
  EXPECT_DOUBLE_EQ(m.ci_low, -0.125);
  EXPECT_DOUBLE_EQ(m.ci_high, -0.125);
  EXPECT_LT(m.p_value, 0.001);
  const MetricComparison one = ComparePairedMeans("success", {a1}, {b1}, {});
  EXPECT_DOUBLE_EQ(one.diff, -0.125);
  EXPECT_LT(one.ci_low, -0.15);  // the per-episode differences -0.5 and +0.25
  EXPECT_GT(one.ci_high, -0.1);
  EXPECT_THROW(ComparePairedMeans("success", {}, {b1}, {}), ConfigError);
  EXPECT_THROW(
      ComparePairedMeans("success", {a1}, {SuccessRun("b", n - 1, [](int) { return 0.0; })}, {}),
      InputError);
}

TEST(CompareDrops, DropsRatioAndDifferenceAreTheAnalyticValues) {
  const int n = 400;
  const auto all = SuccessRun("static", n, [](int) { return 1.0; });
  // A loses every 2nd episode to the obstacles, B every 4th: drops 0.5 and 0.25.
  const auto dyn_a = SuccessRun("a", n, [](int i) { return i % 2 ? 1.0 : 0.0; });
  const auto dyn_b = SuccessRun("b", n, [](int i) { return i % 4 ? 1.0 : 0.0; });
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
  EXPECT_LT(d.drops.ci_low, -0.25);
  EXPECT_LT(d.drops.ci_high, 0);
  EXPECT_LT(d.drops.p_value, 0.001);
  EXPECT_FALSE(DropJson(d)["ratio_ci95_unbounded"].get<bool>());
}

// Route records split the lost runs: of 12 episodes (static: the first 8 succeed), episode i
// has two events, one that did not lengthen the route and one that lengthened it by i * 0.1 m
// (i = 11: cut off, null); the even ones fail with obstacles. Blocking (> 0.5 m or null):
// 6..11; lost: 0, 2, 4, 6 (statically successful, failing); gained: 9, 11. Each count is
// doubled by the two dynamic runs.
TEST(CompareDrops, CountsLostRunsByWhetherAnEventLengthenedTheRoute) {
  const int n = 12;
  auto stat = SuccessRun("static", n, [](int i) { return i < 8 ? 1.0 : 0.0; });
  auto dyn = SuccessRun("dyn", n, [](int i) { return i % 2 ? 1.0 : 0.0; });
  for (int i = 0; i < n; ++i) {
    dyn.results[std::to_string(i)]["dynamic_route_increase_m"] = nlohmann::json::array(
        {0.0, i == n - 1 ? nlohmann::json(nullptr) : nlohmann::json(0.1 * i)});
  }
  const DropComparison d = CompareDrops("success", stat, {dyn, dyn}, stat, {stat}, {});
  const DropSources& a = d.sources_a;
  EXPECT_EQ(a.runs, 24u);
  EXPECT_EQ(a.recorded, 24u);
  EXPECT_EQ(a.blocking, 12u);
  EXPECT_EQ(a.lost_blocking, 2u);
  EXPECT_EQ(a.lost_other, 6u);
  EXPECT_EQ(a.gained, 4u);
  EXPECT_EQ(d.sources_b.runs, 12u);
  EXPECT_EQ(d.sources_b.recorded, 0u);
  EXPECT_EQ(d.sources_b.lost_blocking + d.sources_b.lost_other + d.sources_b.gained, 0u);
  EXPECT_EQ(DropJson(d)["sources_a"]["lost_blocking"].get<int>(), 2);
  EXPECT_NE(DropTable(d, "A", "B").find("| lost, with such an event | 2 | 0 |"), std::string::npos);
  // Without route records the table is left out.
  const DropComparison plain = CompareDrops("success", stat, {stat}, stat, {stat}, {});
  EXPECT_EQ(DropTable(plain, "A", "B").find("lost, with"), std::string::npos);
}

TEST(CompareDrops, DynamicSeedsAreAveragedPerEpisode) {
  const int n = 100;
  const auto all = SuccessRun("static", n, [](int) { return 1.0; });
  // Seed 1 loses the even episodes, seed 2 the odd ones: every episode drops by 0.5, so the
  // bootstrap has nothing to resample and the interval collapses onto the value.
  const auto even = SuccessRun("even", n, [](int i) { return i % 2 ? 1.0 : 0.0; });
  const auto odd = SuccessRun("odd", n, [](int i) { return i % 2 ? 0.0 : 1.0; });
  const DropComparison d = CompareDrops("success", all, {even, odd}, all, {even}, {});
  EXPECT_EQ(d.dynamic_runs_a, 2u);
  EXPECT_EQ(d.dynamic_runs_b, 1u);
  EXPECT_DOUBLE_EQ(d.drops.mean_a, 0.5);
  EXPECT_DOUBLE_EQ(d.drop_a_ci_low, 0.5);
  EXPECT_DOUBLE_EQ(d.drop_a_ci_high, 0.5);
  EXPECT_DOUBLE_EQ(d.drops.mean_b, 0.5);
  // B's drop varies by episode (0 or 1), so its interval does not collapse.
  EXPECT_LT(d.drop_b_ci_low, 0.45);
  EXPECT_GT(d.drop_b_ci_high, 0.55);
}

TEST(CompareDrops, NoBaselineDropGivesNoRatioAndAnUnboundedInterval) {
  const auto all = SuccessRun("static", 50, [](int) { return 1.0; });
  const auto some = SuccessRun("some", 50, [](int i) { return i % 5 ? 1.0 : 0.0; });
  // Over three seeds A drops by +1/3 in the even episodes and -1/3 in the odd ones: exactly 0
  // on average, a float rounding residue in the sums.
  const auto stat = SuccessRun("static_a", 50, [](int i) { return i % 2 ? 0.0 : 1.0; });
  const auto flip = SuccessRun("flip", 50, [](int i) { return i % 2 ? 1.0 : 0.0; });
  const DropComparison d = CompareDrops("success", stat, {stat, stat, flip}, all, {some}, {});
  EXPECT_NEAR(d.drops.mean_a, 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(d.ratio));
  EXPECT_TRUE(std::isinf(d.ratio_ci_high));
  const nlohmann::json j = DropJson(d);
  EXPECT_TRUE(j["ratio"].is_null());
  EXPECT_TRUE(j["ratio_ci95_unbounded"].get<bool>());
}

TEST(CompareDrops, ARareBaselineDropLeavesOnlyTheUpperBoundUnbounded) {
  const int n = 50;
  const auto all = SuccessRun("static", n, [](int) { return 1.0; });
  // A loses 2 of 50 episodes: about 13 % of the resamples hold neither of them.
  const auto dyn_a = SuccessRun("a", n, [](int i) { return i < 2 ? 0.0 : 1.0; });
  const auto dyn_b = SuccessRun("b", n, [](int i) { return i < 1 ? 0.0 : 1.0; });
  const DropComparison d = CompareDrops("success", all, {dyn_a}, all, {dyn_b}, {});
  EXPECT_DOUBLE_EQ(d.ratio, 0.5);
  EXPECT_TRUE(std::isfinite(d.ratio_ci_low));
  EXPECT_GE(d.ratio_ci_low, 0.0);
  EXPECT_TRUE(std::isinf(d.ratio_ci_high));
}

TEST(CompareDrops, NeedsTheSameEpisodesAndRejectsBadInputNamingTheRun) {
  const auto a = SuccessRun("a.json", 10, [](int) { return 1.0; });
  const auto dyn = SuccessRun("dyn.json", 6, [](int) { return 0.0; });  // ids 0..5 only
  EXPECT_EQ(ErrorOf([&] { CompareDrops("success", a, {dyn}, a, {dyn}, {}); }),
            "dyn.json|episode ids");
  CompareConfig subset;
  subset.common_subset = true;
  EXPECT_EQ(CompareDrops("success", a, {dyn}, a, {dyn}, subset).drops.n, 6u);
  EXPECT_EQ(ErrorOf([&] { CompareDrops("success", a, {}, a, {dyn}, {}); }), "a.json|dynamic runs");
  const NamedResults other{"other.json", nlohmann::json{{"x", {{"success", 1}}}}};
  EXPECT_EQ(ErrorOf([&] { CompareDrops("success", a, {other}, a, {dyn}, subset); }),
            "other.json|\"x\"");
  NamedResults no_metric = dyn;
  no_metric.results["3"].erase("success");
  EXPECT_EQ(ErrorOf([&] { CompareDrops("success", a, {dyn}, a, {no_metric}, subset); }),
            "dyn.json|episode 3.success");
  // Only fractions where higher is better have a drop; bad resampling counts are rejected.
  EXPECT_THROW(CompareDrops("steps_taken", a, {dyn}, a, {dyn}, subset), ConfigError);
  CompareConfig zero = subset;
  zero.bootstrap_samples = 0;
  EXPECT_THROW(CompareDrops("success", a, {dyn}, a, {dyn}, zero), ConfigError);
}

}  // namespace
}  // namespace safevln
