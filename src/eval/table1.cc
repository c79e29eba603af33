#include "safevln/eval/table1.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "safevln/cluster/cluster.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/json_number.h"
#include "safevln/core/number_text.h"
#include "safevln/eval/experiment_runs.h"

namespace safevln {
namespace {

// Table I's columns: name in the tables, per-episode field of results.json.
struct Column {
  const char* key;
  const char* field;
};
constexpr Column kStaticColumns[] = {{"sr", "success"},
                                     {"spl", "spl"},
                                     {"wc", "waypoint_collision"},
                                     {"nc", "collision_rate"},
                                     {"clean_sr", "clean_success"},
                                     {"stuck", "stuck"}};

std::string DynName(double p) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", p);
  return buf;
}

struct AgentRuns {
  const nlohmann::json* stat = nullptr;
  std::vector<const nlohmann::json*> dynamic;
};

nlohmann::json Pct(double v) {
  return std::isfinite(v) ? nlohmann::json(100.0 * v) : nlohmann::json();
}

}  // namespace

const std::vector<PaperTable1Row>& PaperTable1() {
  static const std::vector<PaperTable1Row> rows = {{"cwp", "off", 44.0, 38.9, 11.3, 11.5, 40.5},
                                                   {"cwp", "full", 44.9, 39.2, 10.2, 5.8, 41.9},
                                                   {"gridmm", "off", 48.5, 40.7, 11.3, 8.2, 46.3},
                                                   {"gridmm", "full", 49.4, 41.2, 10.2, 4.4, 47.3},
                                                   {"etpnav", "off", 57.1, 49.0, 23.3, 14.0, 54.1},
                                                   {"etpnav", "full", 57.9, 47.8, 22.8, 4.3, 54.3}};
  return rows;
}

std::string Table1Run::Name() const {
  std::string n = agent + "_" + safe_vln;
  if (dynamic > 0) n += "_dyn" + DynName(dynamic) + "_seed" + std::to_string(seed);
  return n;
}

ExperimentRun Table1Run::AsExperimentRun() const { return {Name(), factory, run, record, meta}; }

Table1Result RunTable1(const EpisodeFile& episodes, const GroundTruth* gt,
                       const SceneResolver& scenes, const std::vector<Table1Run>& runs,
                       const Table1Config& config) {
  config.compare.Validate();
  Table1Result out;
  std::vector<nlohmann::json> docs;
  docs.reserve(runs.size());
  for (const Table1Run& r : runs) {
    bool reused = false;
    docs.push_back(CachedRunResults(r.AsExperimentRun(), episodes, gt, scenes, config.cache_dir,
                                    "[table1]", config.progress, &reused));
    (reused ? out.runs_reused : out.runs_computed)++;
  }
  if (!Cluster::Get().is_root()) return out;  // rank 0 makes the table
  std::vector<NamedResults> named;
  for (size_t i = 0; i < runs.size(); ++i) named.push_back({runs[i].Name(), docs[i]});
  std::vector<const NamedResults*> all;
  for (const NamedResults& n : named) all.push_back(&n);
  const std::vector<std::string> ids = PairedEpisodeIds(all, false);

  std::vector<std::string> agents;
  std::map<std::pair<std::string, std::string>, AgentRuns> by;
  for (size_t i = 0; i < runs.size(); ++i) {
    if (std::find(agents.begin(), agents.end(), runs[i].agent) == agents.end()) {
      agents.push_back(runs[i].agent);
    }
    AgentRuns& a = by[{runs[i].agent, runs[i].safe_vln}];
    if (runs[i].dynamic > 0) {
      a.dynamic.push_back(&docs[i]);
    } else {
      a.stat = &docs[i];
    }
  }
  for (const std::string& agent : agents) {
    for (const char* mode : {"off", "full"}) {
      if (!by.count({agent, mode}) || !by.at({agent, mode}).stat) continue;
      const AgentRuns& a = by.at({agent, mode});
      nlohmann::json row = {{"agent", agent}, {"safe_vln", mode}, {"episodes", ids.size()}};
      for (const Column& c : kStaticColumns)
        row[c.key] = Pct(MeanIgnoringNan(EpisodeValues(*a.stat, ids, c.field)));
      row["dc_sr"] = a.dynamic.empty()
                         ? nlohmann::json()
                         : Pct(MeanIgnoringNan(MeanOverRuns(a.dynamic, ids, "success")));
      row["coll_per_m"] = FiniteOrNull(CollisionsPerMetreOf(*a.stat, ids));
      const double ms = MeanIgnoringNan(EpisodeValues(*a.stat, ids, "decision_ms_median"));
      row["decision_ms"] = std::isfinite(ms) ? nlohmann::json(ms) : nlohmann::json();
      out.rows.push_back(row);
    }
    if (!by.count({agent, "off"}) || !by.count({agent, "full"})) continue;
    const AgentRuns& off = by.at({agent, "off"});
    const AgentRuns& full = by.at({agent, "full"});
    // Rates in percent; coll_per_m (per-episode values, paired) as it is.
    auto compare = [&](const char* metric, const std::vector<double>& a,
                       const std::vector<double>& b) {
      const MetricComparison m = ComparePaired(metric, a, b, config.compare);
      const bool rate = std::string(metric) != "coll_per_m";
      auto scaled = [rate](double v) { return rate ? Pct(v) : nlohmann::json(FiniteOrNull(v)); };
      out.comparisons.push_back({{"agent", agent},
                                 {"metric", metric},
                                 {"off", scaled(m.mean_a)},
                                 {"full", scaled(m.mean_b)},
                                 {"diff", scaled(m.diff)},
                                 {"ci", {scaled(m.ci_low), scaled(m.ci_high)}},
                                 {"p", m.p_value},
                                 {"n", m.n}});
      const std::string key = metric;
      const char* what = key == "nc"      ? "N-C falls"
                         : key == "wc"    ? "W-C falls"
                         : key == "sr"    ? "SR is not lower"
                         : key == "dc_sr" ? "D-C SR is not lower"
                                          : nullptr;
      if (what) {
        const bool falls = key == "nc" || key == "wc";
        out.claims.push_back(ClaimFromComparison(
            std::string(what) + " with Safe-VLN (" + agent + ")",
            falls ? ClaimExpect::kLower : ClaimExpect::kNotLower, m, 100.0, "points"));
      }
    };
    if (off.stat && full.stat) {
      for (const Column& c : kStaticColumns) {
        compare(c.key, EpisodeValues(*off.stat, ids, c.field),
                EpisodeValues(*full.stat, ids, c.field));
      }
      compare("coll_per_m", EpisodeValues(*off.stat, ids, "collisions_per_m"),
              EpisodeValues(*full.stat, ids, "collisions_per_m"));
    }
    if (!off.dynamic.empty() && !full.dynamic.empty()) {
      compare("dc_sr", MeanOverRuns(off.dynamic, ids, "success"),
              MeanOverRuns(full.dynamic, ids, "success"));
    }
  }

  std::ostringstream md, csv;
  md << "# Table I: Safe-VLN on each agent family\n\n"
     << ids.size() << " episodes; SR, SPL, W-C, N-C, clean SR, stuck and D-C SR in %; coll./m = "
     << "colliding steps per metre travelled (all episodes together); clean SR = success "
     << "without any colliding step; stuck = ended with < 0.25 m of progress in its last 20 "
     << "actions, one of them colliding; D-C SR = SR with dynamic "
     << "obstacles, averaged over the dynamic seeds; decision ms = mean of the per-episode "
        "median.\n\n"
     << "| agent | Safe-VLN | SR | SPL | W-C | N-C | coll./m | clean SR | stuck | D-C SR "
        "| decision ms | paper SR | paper SPL | paper W-C | paper N-C | paper D-C SR |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  csv << "agent,safe_vln,sr,spl,wc,nc,coll_per_m,clean_sr,stuck,dc_sr,decision_ms,paper_sr,"
         "paper_spl,paper_wc,paper_nc,paper_dc_sr\n";
  for (const nlohmann::json& r : out.rows) {
    const PaperTable1Row* paper = nullptr;
    for (const PaperTable1Row& p : PaperTable1()) {
      if (p.agent == r["agent"] && p.safe_vln == r["safe_vln"]) paper = &p;
    }
    md << "| " << r["agent"].get<std::string>() << " | " << r["safe_vln"].get<std::string>();
    csv << r["agent"].get<std::string>() << "," << r["safe_vln"].get<std::string>();
    for (const char* k :
         {"sr", "spl", "wc", "nc", "coll_per_m", "clean_sr", "stuck", "dc_sr", "decision_ms"}) {
      md << " | " << TableCell(r[k], std::string(k) == "coll_per_m" ? 2 : 1);
      csv << "," << (r[k].is_number() ? ExactNumber(r[k].get<double>()) : "");
    }
    for (double v :
         paper ? std::vector<double>{paper->sr, paper->spl, paper->wc, paper->nc, paper->dc_sr}
               : std::vector<double>(5, NAN)) {
      md << " | " << TableCell(v, 1);
      csv << "," << (std::isnan(v) ? "" : ExactNumber(v));
    }
    md << " |\n";
    csv << "\n";
  }
  md << "\n## Safe-VLN full - off, paired over the episodes\n\n"
     << "| agent | metric | off | full | full - off | 95 % CI | p "
        "|\n|---|---|---|---|---|---|---|\n";
  for (const nlohmann::json& c : out.comparisons) {
    md << "| " << c["agent"].get<std::string>() << " | " << c["metric"].get<std::string>() << " | "
       << TableCell(c["off"], 1) << " | " << TableCell(c["full"], 1) << " | "
       << TableCell(c["diff"], 2) << " | [" << TableCell(c["ci"][0], 2) << ", "
       << TableCell(c["ci"][1], 2) << "] | " << TableCell(c["p"], 4) << " |\n";
  }
  md << "\n## The paper's claims on this benchmark\n\n";
  for (const Claim& c : out.claims) md << "- " << c.Line() << "\n";
  md << "\nCIs: percentile bootstrap (" << config.compare.bootstrap_samples
     << " resamples); p: two-sided sign-flip permutation test ("
     << config.compare.permutation_samples
     << " permutations). The table's coll./m is the ratio of the sums over the episodes; its "
        "paired differences compare the per-episode ratios, whose mean differs.\n";
  MakeDirs(config.out_dir);
  WriteFileAtomic(config.out_dir + "/table1.md", md.str());
  WriteFileAtomic(config.out_dir + "/table1.csv", csv.str());
  nlohmann::json paper = nlohmann::json::array();
  for (const PaperTable1Row& p : PaperTable1()) {
    paper.push_back({{"agent", p.agent},
                     {"safe_vln", p.safe_vln},
                     {"sr", p.sr},
                     {"spl", p.spl},
                     {"wc", p.wc},
                     {"nc", p.nc},
                     {"dc_sr", p.dc_sr}});
  }
  nlohmann::json records = nlohmann::json::object();
  for (const Table1Run& r : runs) records[r.Name()] = r.record;
  nlohmann::json claims = nlohmann::json::array();
  for (const Claim& c : out.claims) claims.push_back(c.ToJson());
  WriteJsonFile(config.out_dir + "/table1.json", {{"rows", out.rows},
                                                  {"comparisons", out.comparisons},
                                                  {"claims", claims},
                                                  {"paper", paper},
                                                  {"runs", records},
                                                  {"episodes", ids.size()}});
  return out;
}

}  // namespace safevln
