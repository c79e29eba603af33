#include "safevln/eval/safe_vln_demo.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>

#include "safevln/core/file_io.h"
#include "safevln/eval/cluster_run.h"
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

// W-C over every paired run: per episode the mean over the baseline's static and dynamic runs
// against the same mean of Safe-VLN's. The mask acts on every decision of every run, and the
// per-episode mean over the runs is a less noisy paired measure than one pair of runs (the
// paths, and so the decisions, differ between the runs of a pair).
void WaypointCollisionOverRuns(const std::map<std::string, RunResult>& runs,
                               const SafeVlnDemoConfig& config, std::ostringstream& md,
                               nlohmann::json& summary) {
  std::vector<std::string> names_a = {config.baseline}, names_b = {config.safe};
  names_a.insert(names_a.end(), config.baseline_dynamic.begin(), config.baseline_dynamic.end());
  names_b.insert(names_b.end(), config.safe_dynamic.begin(), config.safe_dynamic.end());
  const std::vector<NamedResults> a = PresentResults(runs, names_a);
  const std::vector<NamedResults> b = PresentResults(runs, names_b);
  if (a.size() < 2 || a.size() != b.size()) return;  // no dynamic run: the pair above says it
  const MetricComparison m = ComparePairedMeans("waypoint_collision", a, b, {});
  md << "\n### W-C over every paired run: " << config.baseline << " (A) vs " << config.safe
     << " (B)\n\nPer episode the mean over the static run and the " << a.size() - 1
     << " runs with dynamic obstacles.\n\n"
     << ComparisonTable({m}, config.baseline, config.safe);
  summary["waypoint_collision_over_runs"] = ComparisonJson({m});
}

}  // namespace

std::vector<PicturedEpisode> ChooseDemoEpisodes(const RunResult& baseline, const RunResult& safe,
                                                int n) {
  std::map<int, const EpisodeResult*> in_safe;
  for (const EpisodeResult& e : safe.episodes) in_safe[e.episode_id] = &e;
  struct Pair {
    int id;
    double nc_drop;  // N-C baseline - safe
    bool gained, lost;
    const EpisodeMetrics *a, *b;
  };
  std::vector<Pair> pairs;
  for (const EpisodeResult& e : baseline.episodes) {
    const auto it = in_safe.find(e.episode_id);
    if (it == in_safe.end()) continue;
    const EpisodeMetrics &a = e.metrics, &b = it->second->metrics;
    pairs.push_back({e.episode_id, a.collision_rate - b.collision_rate,
                     a.success == 0 && b.success > 0, a.success > 0 && b.success == 0, &a, &b});
  }
  // Largest N-C drop first, ties by id.
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const Pair& x, const Pair& y) { return x.nc_drop > y.nc_drop; });
  std::vector<PicturedEpisode> out;
  auto taken = [&](int id) {
    return std::any_of(out.begin(), out.end(), [id](const auto& p) { return p.episode_id == id; });
  };
  // "N-C 75.3% -> 19.7%, success 0 -> 1" (baseline -> safe).
  auto describe = [](const Pair& p) {
    char buf[128];
    std::snprintf(buf, sizeof(buf), "N-C %.1f%% -> %.1f%%, success %.0f -> %.0f",
                  100.0 * p.a->collision_rate, 100.0 * p.b->collision_rate, p.a->success,
                  p.b->success);
    return std::string(buf);
  };
  auto reduction = [](const Pair& p, const char* which) {
    return p.nc_drop > 0 ? std::string(which) + " N-C reduction"
                         : std::string("no N-C reduction left (") + which + " N-C change)";
  };
  auto add_first = [&](bool (*want)(const Pair&), const std::string& why) {
    for (const Pair& p : pairs) {
      if (static_cast<int>(out.size()) < n && want(p) && !taken(p.id)) {
        out.push_back({p.id, why + " (" + describe(p) + ")"});
        return;
      }
    }
  };
  if (!pairs.empty()) add_first([](const Pair&) { return true; }, reduction(pairs[0], "largest"));
  add_first([](const Pair& p) { return p.gained; }, "success gained");
  add_first([](const Pair& p) { return p.lost; }, "success lost");
  for (const Pair& p : pairs) {
    if (static_cast<int>(out.size()) >= n) break;
    if (!taken(p.id))
      out.push_back({p.id, reduction(p, "next largest") + " (" + describe(p) + ")"});
  }
  return out;
}

nlohmann::json RunSafeVlnDemo(const EpisodeFile& episodes, const GroundTruth* gt,
                              const SceneResolver& scenes, const std::vector<DemoRun>& runs,
                              const SafeVlnDemoConfig& config, std::string* report) {
  // Under mpirun every run is spread over the ranks; rank 0 writes, compares and draws.
  const Cluster& cluster = Cluster::Get();
  if (cluster.is_root()) MakeDirs(config.out_dir);
  std::map<std::string, RunResult> results;
  std::vector<SafetyRow> rows;
  std::vector<std::pair<std::string, EpisodeMetrics>> metric_rows;
  nlohmann::json summary = {{"runs", nlohmann::json::object()}};
  for (const DemoRun& r : runs) {
    if (cluster.is_root()) std::fprintf(stderr, "[demo] run %s\n", r.name.c_str());
    RunResult result = RunEpisodesOnCluster(cluster, episodes, gt, scenes, r.factory, r.run);
    if (!cluster.is_root()) continue;
    WriteRunOutputs(config.out_dir + "/" + r.name, r.name, result, r.meta);
    summary["runs"][r.name] = ReadJsonFile(config.out_dir + "/" + r.name + "/metrics.json");
    rows.push_back({r.name, result.mean, result.agent_means});
    metric_rows.emplace_back(r.name, result.mean);
    results.emplace(r.name, std::move(result));
  }
  if (!cluster.is_root()) return nlohmann::json();
  std::ostringstream md;
  md << SafetyTable(rows) << "\n" << MetricsTable(metric_rows);
  for (const auto& [a, b] : config.comparisons) Compare(results, a, b, md, summary);
  WaypointCollisionOverRuns(results, config, md, summary);
  DropTableFor(results, config, md, summary);
  WriteFileAtomic(config.out_dir + "/table.md", md.str());
  // Pictures: the episodes where the two runs differ most (see ChooseDemoEpisodes), drawn for
  // both.
  if (config.pictures > 0 && results.count(config.baseline) && results.count(config.safe)) {
    const std::vector<PicturedEpisode> chosen =
        ChooseDemoEpisodes(results.at(config.baseline), results.at(config.safe), config.pictures);
    md << "\n### Pictured episodes (" << config.baseline << " vs " << config.safe << ")\n\n";
    for (const PicturedEpisode& p : chosen) {
      nlohmann::json entry = {{"episode_id", p.episode_id}, {"why", p.why}};
      md << "- episode " << p.episode_id << ": " << p.why << ":";
      for (const std::string& name : {config.baseline, config.safe}) {
        const DemoRun& run = *std::find_if(runs.begin(), runs.end(),
                                           [&](const DemoRun& r) { return r.name == name; });
        const std::string png =
            config.out_dir + "/episode_" + std::to_string(p.episode_id) + "_" + name + ".png";
        EpisodeFigureOptions fig = config.figure;
        fig.run_label = run.label.empty() ? name : run.label;
        VisualizeEpisode(episodes, p.episode_id, gt, scenes, run.factory, run.run, fig, png);
        entry["files"].push_back(png);
        md << " " << png;
      }
      md << "\n";
      summary["pictures"].push_back(entry);
    }
  }
  WriteJsonFile(config.out_dir + "/summary.json", summary);
  if (report) *report = md.str();
  return summary;
}

}  // namespace safevln
