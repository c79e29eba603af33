#include "safevln/eval/safe_vln_demo.h"

#include <algorithm>
#include <map>
#include <sstream>

#include "safevln/core/file_io.h"
#include "safevln/eval/compare.h"
#include "safevln/eval/episode_viz.h"

namespace safevln {
namespace {

nlohmann::json ResultsJson(const RunResult& run) {
  nlohmann::json j = nlohmann::json::object();
  for (const EpisodeResult& e : run.episodes) {
    j[std::to_string(e.episode_id)] = EpisodeResultJson(e);
  }
  return j;
}

// Episode ids of `run` with the most colliding steps (ties: lower id).
std::vector<int> MostColliding(const RunResult& run, int n) {
  std::vector<const EpisodeResult*> order;
  for (const EpisodeResult& e : run.episodes) order.push_back(&e);
  std::stable_sort(order.begin(), order.end(), [](const EpisodeResult* a, const EpisodeResult* b) {
    return a->metrics.collisions > b->metrics.collisions;
  });
  std::vector<int> ids;
  for (int i = 0; i < n && i < static_cast<int>(order.size()); ++i) {
    ids.push_back(order[i]->episode_id);
  }
  return ids;
}

void Compare(const std::map<std::string, RunResult>& runs, const std::string& a,
             const std::string& b, std::ostringstream& md, nlohmann::json& summary) {
  if (!runs.count(a) || !runs.count(b)) return;
  const auto rows = CompareResults({a, ResultsJson(runs.at(a))}, {b, ResultsJson(runs.at(b))}, {});
  std::vector<MetricComparison> keep;
  for (const auto& r : rows) {
    if (r.metric == "success" || r.metric == "spl" || r.metric == "collision_rate" ||
        r.metric == "waypoint_collision" || r.metric == "distance_to_goal") {
      keep.push_back(r);
    }
  }
  md << "\n### " << a << " (A) vs " << b << " (B)\n\n" << ComparisonTable(keep, a, b);
  summary["compare"][a + " vs " + b] = ComparisonJson(keep);
}

std::vector<NamedResults> PresentResults(const std::map<std::string, RunResult>& runs,
                                         const std::vector<std::string>& names) {
  std::vector<NamedResults> docs;
  for (const std::string& n : names) {
    if (runs.count(n)) docs.push_back({n, ResultsJson(runs.at(n))});
  }
  return docs;
}

// The SR drop that dynamic obstacles cause, without and with Safe-VLN, over every seed run.
void DropTableFor(const std::map<std::string, RunResult>& runs, const SafeVlnDemoConfig& config,
                  std::ostringstream& md, nlohmann::json& summary) {
  const std::vector<NamedResults> dyn_a = PresentResults(runs, config.baseline_dynamic);
  const std::vector<NamedResults> dyn_b = PresentResults(runs, config.safe_dynamic);
  if (!runs.count(config.baseline) || !runs.count(config.safe) || dyn_a.empty() || dyn_b.empty()) {
    return;
  }
  const DropComparison d =
      CompareDrops("success", {config.baseline, ResultsJson(runs.at(config.baseline))}, dyn_a,
                   {config.safe, ResultsJson(runs.at(config.safe))}, dyn_b, {});
  md << "\n### SR drop under dynamic obstacles: " << config.baseline << " (A) vs " << config.safe
     << " (B)\n\n"
     << DropTable(d, config.baseline, config.safe);
  summary["dynamic_sr_drop"] = DropJson(d);
}

}  // namespace

nlohmann::json RunSafeVlnDemo(const EpisodeFile& episodes, const GroundTruth* gt,
                              const SceneResolver& scenes, const std::vector<DemoRun>& runs,
                              const SafeVlnDemoConfig& config, std::string* report) {
  MakeDirs(config.out_dir);
  std::map<std::string, RunResult> results;
  std::vector<SafetyRow> rows;
  std::vector<std::pair<std::string, EpisodeMetrics>> metric_rows;
  nlohmann::json summary = {{"runs", nlohmann::json::object()}};
  for (const DemoRun& r : runs) {
    std::fprintf(stderr, "[demo] run %s\n", r.name.c_str());
    RunResult result = RunEpisodes(episodes, gt, scenes, r.factory, r.run);
    WriteRunOutputs(config.out_dir + "/" + r.name, r.name, result, r.meta);
    summary["runs"][r.name] = ReadJsonFile(config.out_dir + "/" + r.name + "/metrics.json");
    rows.push_back({r.name, result.mean, result.agent_means});
    metric_rows.emplace_back(r.name, result.mean);
    results.emplace(r.name, std::move(result));
  }
  std::ostringstream md;
  md << SafetyTable(rows) << "\n" << MetricsTable(metric_rows);
  for (const auto& [a, b] : config.comparisons) Compare(results, a, b, md, summary);
  DropTableFor(results, config, md, summary);
  WriteFileAtomic(config.out_dir + "/table.md", md.str());
  // Pictures: the baseline's most colliding episodes, drawn for the first two runs.
  if (!runs.empty() && config.pictures > 0) {
    const std::vector<int> ids = MostColliding(results.at(runs[0].name), config.pictures);
    for (size_t k = 0; k < runs.size() && k < 2; ++k) {
      for (int id : ids) {
        const std::string png =
            config.out_dir + "/episode_" + std::to_string(id) + "_" + runs[k].name + ".png";
        VisualizeEpisode(episodes, id, gt, scenes, runs[k].factory, runs[k].run, png);
        summary["pictures"].push_back(png);
      }
    }
  }
  WriteJsonFile(config.out_dir + "/summary.json", summary);
  if (report) *report = md.str();
  return summary;
}

}  // namespace safevln
