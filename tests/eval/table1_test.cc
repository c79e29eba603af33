#include "safevln/eval/table1.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "house_episodes.h"
#include "safevln/core/file_io.h"

namespace safevln {
namespace {

// One generated house with 8 point-goal episodes. Stand-in agents: "off" walks forward, "full"
// is the oracle, so every difference is known in advance.
class Table1Test : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One directory per process: ctest runs the tests of this suite in parallel processes, and
    // a cache of another process (or an earlier invocation) would be reused.
    dir_ = new std::string(::testing::TempDir() + "/table1_test_" + std::to_string(getpid()));
    std::filesystem::remove_all(*dir_);
    Rng rng(7);
    testing_support::AddHouseWithPointGoals(*dir_, "scenes/h.ply", 8, 4, 12, rng, &file_);
  }
  static Table1Run Run(const std::string& mode, double dynamic, uint64_t seed) {
    Table1Run r;
    r.agent = "x";
    r.safe_vln = mode;
    r.dynamic = dynamic;
    r.seed = seed;
    const std::string agent = mode == "full" ? "oracle" : "forward";
    r.factory = [agent] { return MakeBaselineAgent(agent); };
    r.run.progress = false;
    r.run.seed = seed;
    r.record = {{"agent", agent}, {"dynamic", dynamic}, {"seed", seed}};
    return r;
  }
  static std::vector<Table1Run> Runs() {
    return {Run("off", 0, 1), Run("off", 0.1, 1), Run("full", 0, 1), Run("full", 0.1, 1)};
  }
  static Table1Config Config(const std::string& out) {
    Table1Config c;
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
std::string* Table1Test::dir_ = nullptr;
EpisodeFile Table1Test::file_;

TEST_F(Table1Test, RowsAndPairedDifferencesComeFromThePerEpisodeResults) {
  const Table1Result t = RunTable1(file_, nullptr, {*dir_}, Runs(), Config("a"));
  ASSERT_EQ(t.rows.size(), 2u);
  const auto& off = t.rows[0];
  const auto& full = t.rows[1];
  EXPECT_EQ(off["safe_vln"], "off");
  EXPECT_DOUBLE_EQ(full["sr"].get<double>(), 100.0);  // the oracle always arrives
  EXPECT_DOUBLE_EQ(full["dc_sr"].get<double>(), 100.0);
  // The table's SR is the mean of the run's per-episode success.
  const nlohmann::json results =
      ReadJsonFile(*dir_ + "/cache/x_off_" + RunCacheKey(Runs()[0].record) + "/results.json");
  double sr = 0;
  for (const auto& [id, e] : results.items()) sr += e["success"].get<double>();
  EXPECT_NEAR(off["sr"].get<double>(), 100.0 * sr / results.size(), 1e-9);
  bool found = false;
  for (const auto& c : t.comparisons) {
    if (c["metric"] != "sr") continue;
    found = true;
    EXPECT_NEAR(c["diff"].get<double>(), full["sr"].get<double>() - off["sr"].get<double>(), 1e-9);
    EXPECT_LE(c["ci"][0].get<double>(), c["diff"].get<double>());
    EXPECT_GE(c["ci"][1].get<double>(), c["diff"].get<double>());
    EXPECT_EQ(c["n"], 8);
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(t.runs_computed, 4);
  for (const char* f : {"table1.md", "table1.csv", "table1.json"}) {
    EXPECT_TRUE(FileExists(*dir_ + "/a/" + f)) << f;
  }
}

TEST_F(Table1Test, ASecondCallReusesEveryRunAndAChangedRecordRunsAgain) {
  RunTable1(file_, nullptr, {*dir_}, Runs(), Config("b1"));
  const Table1Result again = RunTable1(file_, nullptr, {*dir_}, Runs(), Config("b2"));
  EXPECT_EQ(again.runs_reused, 4);
  EXPECT_EQ(again.runs_computed, 0);
  EXPECT_EQ(ReadFileBytes(*dir_ + "/b1/table1.csv"), ReadFileBytes(*dir_ + "/b2/table1.csv"));
  // Another seed is another record: that run is computed, the rest reused.
  std::vector<Table1Run> runs = Runs();
  runs[1] = Run("off", 0.1, 2);
  const Table1Result changed = RunTable1(file_, nullptr, {*dir_}, runs, Config("b3"));
  EXPECT_EQ(changed.runs_computed, 1);
  // A run without its record file (killed before the end) is not taken for finished.
  const std::string killed =
      *dir_ + "/cache/x_full_" + RunCacheKey(Runs()[2].record) + "/run_record.json";
  ASSERT_TRUE(FileExists(killed));
  std::remove(killed.c_str());
  EXPECT_EQ(RunTable1(file_, nullptr, {*dir_}, Runs(), Config("b4")).runs_computed, 1);
}

TEST(PaperTable1, HoldsThePublishedRows) {
  ASSERT_EQ(PaperTable1().size(), 6u);
  EXPECT_EQ(PaperTable1()[4].agent, "etpnav");
  EXPECT_DOUBLE_EQ(PaperTable1()[4].sr, 57.1);
  EXPECT_DOUBLE_EQ(PaperTable1()[5].nc, 4.3);
}

}  // namespace
}  // namespace safevln
