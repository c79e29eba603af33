// Undefined numbers through every result writer: a NaN or infinite metric becomes null in
// JSON and "-" in tables and CSVs, never "nan" or "inf"; tables print rates in percent of the
// fractions the JSON holds; a trajectory survives the journal's JSON round trip unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <limits>
#include <string>

#include "safevln/core/file_io.h"
#include "safevln/core/number_text.h"
#include "safevln/eval/compare.h"
#include "safevln/eval/episode_runner.h"
#include "safevln/eval/run_journal.h"
#include "safevln/eval/waypoint_eval.h"

namespace safevln {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// "nan" or "inf" anywhere (case-insensitive): what no output may hold.
bool HoldsNonFinite(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text.find("nan") != std::string::npos || text.find("inf") != std::string::npos;
}

// An episode of three actions (forward, forward with a collision, stop) with undefined nDTW
// and SPL and an agent stat that is NaN.
EpisodeResult UndefinedEpisode() {
  EpisodeResult r;
  r.episode_id = 7;
  r.scene_id = "scenes/a.ply";
  r.instruction_text = "walk";
  r.trace.positions = {Vec3f(0, 0, 0), Vec3f(0.25f, 0, 0), Vec3f(0.25f, 0, 0), Vec3f(0.25f, 0, 0)};
  r.trace.collided = {false, true, false};
  r.trace.called_stop = true;
  r.steps.headings_rad = {0.0f, 0.0f, 0.0f, 0.0f};
  r.steps.actions = {Action::kMoveForward, Action::kMoveForward, Action::kStop};
  r.steps.events = {"decision", "", "stall+reselection"};
  r.metrics.path_length = 0.25;
  r.metrics.ndtw = kNaN;
  r.metrics.spl = kInf;
  r.metrics.success = 1;
  r.metrics.steps = 3;
  r.metrics.collisions = 1;
  r.agent_stats = {{"decision_ms_median", kNaN}, {"waypoint_collision", -kInf}};
  return r;
}

TEST(NumberText, UndefinedIsADash) {
  EXPECT_EQ(TableCell(kNaN, 2), "-");
  EXPECT_EQ(TableCell(-kInf, 1), "-");
  EXPECT_EQ(PercentTableCell(kInf, 1), "-");
  EXPECT_EQ(SignedCell(kNaN, 1), "-");
  EXPECT_EQ(FormatCell("%.3g", kNaN), "-");
  EXPECT_EQ(ExactNumber(kNaN), "-");
  EXPECT_EQ(PercentTableCell(0.4567, 1), "45.7");
  EXPECT_EQ(SignedCell(0.5, 1), "+0.5");
  EXPECT_EQ(ExactNumber(0.1), "0.1");
}

TEST(OutputNumbers, RunOutputsHoldNoNanOrInf) {
  const std::string dir = ::testing::TempDir() + "/output_numbers_run";
  RunResult run;
  run.episodes = {UndefinedEpisode()};
  run.mean = run.episodes[0].metrics;
  run.agent_means = MeanAgentStats(run.episodes);
  run.seconds = 0;  // no time measured: episodes per second is undefined
  run.num_threads = 1;
  WriteRunOutputs(dir, "undefined", run, {{"note", "test"}});
  for (const char* f :
       {"/results.json", "/metrics.json", "/metrics.csv", "/table.md", "/trajectories.jsonl"}) {
    const std::string text = ReadFileBytes(dir + f);
    EXPECT_FALSE(HoldsNonFinite(text)) << f << ":\n" << text;
  }
  const nlohmann::json metrics = ReadJsonFile(dir + "/metrics.json");
  EXPECT_TRUE(metrics["aggregate"]["ndtw"].is_null());
  EXPECT_TRUE(metrics["aggregate"]["spl"].is_null());
  EXPECT_TRUE(metrics["episodes_per_second"].is_null());
  EXPECT_GT(metrics["peak_memory_mib"].get<double>(), 0.0);
  const nlohmann::json results = ReadJsonFile(dir + "/results.json");
  EXPECT_TRUE(results["7"]["ndtw"].is_null());
  EXPECT_TRUE(results["7"]["decision_ms_median"].is_null());
  EXPECT_NE(ReadFileBytes(dir + "/metrics.csv").find(",-,"), std::string::npos);
  // SR 1 -> "100.0" in the table, 1 in the JSON.
  EXPECT_EQ(metrics["aggregate"]["success"].get<double>(), 1.0);
  EXPECT_NE(ReadFileBytes(dir + "/table.md").find("| 100.0 |"), std::string::npos);
}

TEST(OutputNumbers, TablesPrintUndefinedAsDash) {
  EpisodeMetrics m;
  m.success = 0.25;
  m.ndtw = kNaN;
  const std::string metrics = MetricsTable({{"run", m}});
  EXPECT_FALSE(HoldsNonFinite(metrics)) << metrics;
  EXPECT_NE(metrics.find("| 25.0 |"), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("| - |"), std::string::npos) << metrics;
  const std::string safety = SafetyTable({{"run", m, {{"decision_ms_median", kNaN}}}});
  EXPECT_FALSE(HoldsNonFinite(safety)) << safety;
}

TEST(OutputNumbers, CompareWritersMapNonFinite) {
  MetricComparison c;
  c.metric = "success";
  c.n = 0;
  c.mean_a = kNaN;
  c.mean_b = 0.5;
  c.diff = kNaN;
  c.ci_low = -kInf;
  c.ci_high = kInf;
  c.p_value = kNaN;
  const std::string table = ComparisonTable({c}, "A", "B");
  EXPECT_FALSE(HoldsNonFinite(table)) << table;
  EXPECT_NE(table.find("| success (%) | 0 | - | 50.00 |"), std::string::npos) << table;
  const nlohmann::json j = ComparisonJson({c});
  EXPECT_FALSE(HoldsNonFinite(j.dump())) << j.dump();
  EXPECT_TRUE(j["success"]["mean_a"].is_null());
  EXPECT_EQ(j["success"]["mean_b"].get<double>(), 0.5);
  DropComparison d;
  d.metric = "success";
  d.drops = c;
  d.ratio = kInf;
  d.ratio_ci_high = kInf;
  const std::string drop = DropTable(d, "A", "B");
  EXPECT_FALSE(HoldsNonFinite(drop)) << drop;
  EXPECT_FALSE(HoldsNonFinite(DropJson(d).dump()));
}

TEST(OutputNumbers, WaypointEvalWritersMapNonFinite) {
  WaypointEvalRow r;
  r.predictor = "learned";
  r.mask = "2d@1.0";
  r.noise = "none";
  r.delta = 1e-4f;
  r.metrics.waypoint_collision = 0.125;
  r.metrics.target_to_prediction_m = kNaN;
  r.metrics.hausdorff_m = kInf;
  r.metrics.p_o = 0.5;
  const std::string table = WaypointEvalTable({r});
  EXPECT_FALSE(HoldsNonFinite(table)) << table;
  EXPECT_NE(table.find(" 12.50 "), std::string::npos) << table;  // W-C in %
  EXPECT_NE(table.find(" 50.0 "), std::string::npos) << table;   // p_o in %
  const std::string csv = WaypointEvalCsv({r});
  EXPECT_FALSE(HoldsNonFinite(csv)) << csv;
  EXPECT_NE(csv.find(",0.125000,"), std::string::npos) << csv;  // fractions for machines
  const nlohmann::json j = WaypointEvalJson({r});
  EXPECT_TRUE(j["rows"][0]["target_to_prediction_m"].is_null());
  EXPECT_EQ(j["rows"][0]["p_o"].get<double>(), 0.5);
}

TEST(Trajectory, JournalRoundTripKeepsTheLine) {
  const EpisodeResult r = UndefinedEpisode();
  const nlohmann::json line = TrajectoryJson(r);
  ASSERT_EQ(line["steps"].size(), 3u);
  EXPECT_EQ(line["steps"][1]["collided"], true);
  EXPECT_TRUE(line["steps"][1]["event"].is_null());
  EXPECT_EQ(line["steps"][2]["action"], "STOP");
  EXPECT_EQ(line["final"]["position"][0].get<double>(), 0.25);
  const EpisodeResult back = EpisodeFromRecord(EpisodeRecordJson(r));
  EXPECT_EQ(TrajectoryJson(back).dump(), line.dump());
  EXPECT_EQ(back.trace.positions, r.trace.positions);
  EXPECT_EQ(back.steps.events, r.steps.events);
}

}  // namespace
}  // namespace safevln
