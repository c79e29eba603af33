// Experiments as data: rows, paired comparisons and claims come from the per-episode results;
// claims follow their CIs; a second call reuses every cached run; bad specs are refused.
#include "safevln/eval/experiment.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "house_episodes.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"

namespace safevln {
namespace {

TEST(Claim, FollowsTheCiOfThePairedDifference) {
  MetricComparison m;
  m.metric = "nc";
  m.n = 10;
  m.diff = -0.038;
  m.ci_low = -0.051;
  m.ci_high = -0.025;
  const Claim lower = ClaimFromComparison("N-C falls", ClaimExpect::kLower, m, 100, "points");
  EXPECT_TRUE(lower.reproduced);
  EXPECT_EQ(lower.Line(), "N-C falls: reproduced, -3.80 points [-5.10, -2.50]");
  EXPECT_FALSE(ClaimFromComparison("x", ClaimExpect::kHigher, m, 100, "points").reproduced);
  EXPECT_FALSE(ClaimFromComparison("x", ClaimExpect::kNotLower, m, 100, "points").reproduced);
  EXPECT_TRUE(ClaimFromComparison("x", ClaimExpect::kNotHigher, m, 100, "points").reproduced);
  m.ci_high = 0.01;  // the CI straddles 0: neither lower nor higher, both "not" claims hold
  EXPECT_FALSE(ClaimFromComparison("x", ClaimExpect::kLower, m, 100, "points").reproduced);
  EXPECT_TRUE(ClaimFromComparison("x", ClaimExpect::kNotLower, m, 100, "points").reproduced);
  EXPECT_TRUE(ClaimFromComparison("x", ClaimExpect::kNotHigher, m, 100, "points").reproduced);
  m.n = 0;  // nothing paired: nothing reproduced
  EXPECT_FALSE(ClaimFromComparison("x", ClaimExpect::kNotLower, m, 100, "points").reproduced);
}

// One generated house, 6 point-goal episodes; "forward" walks into walls, the oracle arrives.
class ExperimentTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(::testing::TempDir() + "/experiment_test_" + std::to_string(getpid()));
    std::filesystem::remove_all(*dir_);
    Rng rng(11);
    testing_support::AddHouseWithPointGoals(*dir_, "scenes/h.ply", 6, 4, 12, rng, &file_);
  }
  static ExperimentRun Run(const std::string& agent) {
    ExperimentRun r;
    r.name = agent;
    r.factory = [agent] { return MakeBaselineAgent(agent); };
    r.run.progress = false;
    r.record = {{"agent", agent}};
    return r;
  }
  static ExperimentSpec Spec() {
    ExperimentSpec s;
    s.name = "t";
    s.title = "Test";
    s.sources = {{"one", &file_, nullptr, SceneResolver{*dir_}}};
    s.runs = {Run("forward"), Run("oracle")};
    s.rows = {{{"forward"}, 0, {{"sr", 12.5}}}, {{"oracle"}, 1, {}}};
    s.columns = StandardColumns();
    s.comparisons = {{0, 1}};
    s.claims = {{"SR rises with the oracle", 0, 1, "sr", ClaimExpect::kHigher},
                {"N-C falls with the oracle", 0, 1, "nc", ClaimExpect::kNotHigher}};
    return s;
  }
  static ExperimentConfig Config(const std::string& out) {
    ExperimentConfig c;
    c.out_dir = *dir_ + "/" + out;
    c.cache_dir = *dir_ + "/cache";
    c.progress = false;
    c.compare.bootstrap_samples = 1000;
    c.compare.permutation_samples = 1000;
    return c;
  }
  static std::string* dir_;
  static EpisodeFile file_;
};
std::string* ExperimentTest::dir_ = nullptr;
EpisodeFile ExperimentTest::file_;

TEST_F(ExperimentTest, RowsComparisonsAndClaimsComeFromThePerEpisodeResults) {
  const ExperimentResult r = RunExperiment(Spec(), Config("a"));
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.runs_computed, 2);
  EXPECT_DOUBLE_EQ(r.rows[1]["sr"].get<double>(), 100.0);
  EXPECT_DOUBLE_EQ(r.rows[1]["clean_sr"].get<double>(), 100.0);  // the oracle never collides
  EXPECT_DOUBLE_EQ(r.rows[1]["coll_per_m"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(r.rows[0]["paper_sr"].get<double>(), 12.5);
  EXPECT_EQ(r.rows[0]["episodes"], 6);
  // coll./m is the ratio of the sums over the forward walker's episodes.
  const nlohmann::json fw = r.docs[0];
  double c = 0, m = 0;
  for (const auto& [id, e] : fw.items()) {
    c += e["collisions"].get<double>();
    m += std::max(e["path_length"].get<double>(), 0.25);
  }
  EXPECT_NEAR(r.rows[0]["coll_per_m"].get<double>(), c / m, 1e-12);
  // One comparison per column; SR's difference is the rows' difference.
  ASSERT_EQ(r.comparisons.size(), StandardColumns().size());
  EXPECT_EQ(r.comparisons[0]["metric"], "sr");
  EXPECT_NEAR(r.comparisons[0]["diff"].get<double>(),
              r.rows[1]["sr"].get<double>() - r.rows[0]["sr"].get<double>(), 1e-9);
  ASSERT_EQ(r.claims.size(), 2u);
  const double sr_low = r.comparisons[0]["ci"][0].get<double>();
  EXPECT_EQ(r.claims[0].reproduced, sr_low > 0);
  EXPECT_DOUBLE_EQ(r.claims[0].ci_low, sr_low);
  const std::string md = ReadFileBytes(*dir_ + "/a/table.md");
  EXPECT_NE(md.find("| run | SR | SPL | W-C | N-C | coll./m | clean SR | stuck | paper SR |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("- " + r.claims[0].Line()), std::string::npos);
  const nlohmann::json j = ReadJsonFile(*dir_ + "/a/results.json");
  EXPECT_EQ(j["claims"][1]["claim"], "N-C falls with the oracle");
  EXPECT_EQ(j["rows"], r.rows);
  EXPECT_TRUE(FileExists(*dir_ + "/a/table.csv"));
}

TEST_F(ExperimentTest, ASecondCallReusesItsRuns) {
  RunExperiment(Spec(), Config("b1"));
  const ExperimentResult again = RunExperiment(Spec(), Config("b2"));
  EXPECT_EQ(again.runs_reused, 2);
  EXPECT_EQ(again.runs_computed, 0);
  EXPECT_EQ(ReadFileBytes(*dir_ + "/b1/table.csv"), ReadFileBytes(*dir_ + "/b2/table.csv"));
}

TEST_F(ExperimentTest, AColumnCanReadAnotherRunOfItsRow) {
  ExperimentSpec s = Spec();
  s.columns.push_back(
      {"sr_other", "SR (other run)", "success", ExperimentColumn::Kind::kPercent, 1, ""});
  s.rows[0].column_runs = {{"sr_other", 1}};
  const ExperimentResult r = RunExperiment(s, Config("d"));
  EXPECT_DOUBLE_EQ(r.rows[0]["sr_other"].get<double>(), 100.0);  // the oracle's
  EXPECT_DOUBLE_EQ(r.rows[1]["sr_other"].get<double>(), 100.0);
  EXPECT_LT(r.rows[0]["sr"].get<double>(), 100.0);  // the forward walker's own
  s.rows[0].column_runs = {{"sr_other", 7}};
  EXPECT_THROW(RunExperiment(s, Config("d2")), ConfigError);
  s.rows[0].column_runs = {{"nope", 1}};
  EXPECT_THROW(RunExperiment(s, Config("d2")), ConfigError);
}

// The paper's SR falls from the forward walker to the oracle (made up: 90 -> 10); ours rises
// with the whole CI above 0, so the table says the benchmark disagrees. With the paper's
// rise (10 -> 90) it does not.
TEST_F(ExperimentTest, ADifferenceOfTheOtherSignThanThePapersIsADisagreement) {
  ExperimentSpec s = Spec();
  s.rows[0].paper = {{"sr", 90.0}};
  s.rows[1].paper = {{"sr", 10.0}};
  const ExperimentResult r = RunExperiment(s, Config("e"));
  ASSERT_EQ(r.disagreements.size(), 1u);
  EXPECT_EQ(r.disagreements[0].rfind("SR, oracle against forward: ours +", 0), 0u)
      << r.disagreements[0];
  EXPECT_NE(r.disagreements[0].find("the paper's -80.00"), std::string::npos);
  EXPECT_NE(ReadFileBytes(*dir_ + "/e/table.md").find("## Where this benchmark disagrees"),
            std::string::npos);
  EXPECT_EQ(ReadJsonFile(*dir_ + "/e/results.json")["disagreements"].size(), 1u);
  s.rows[0].paper = {{"sr", 10.0}};
  s.rows[1].paper = {{"sr", 90.0}};
  EXPECT_TRUE(RunExperiment(s, Config("e2")).disagreements.empty());
}

TEST_F(ExperimentTest, RefusesASpecWhoseIndicesOrColumnsDoNotMatch) {
  ExperimentSpec bad = Spec();
  bad.rows[0].run = 5;
  EXPECT_THROW(RunExperiment(bad, Config("c")), ConfigError);
  bad = Spec();
  bad.claims[0].column = "nope";
  EXPECT_THROW(RunExperiment(bad, Config("c")), ConfigError);
  bad = Spec();
  bad.runs[1].name = "forward";
  EXPECT_THROW(RunExperiment(bad, Config("c")), ConfigError);
  EXPECT_FALSE(FileExists(*dir_ + "/c"));
}

}  // namespace
}  // namespace safevln
