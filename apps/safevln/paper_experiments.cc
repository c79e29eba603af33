// `safevln experiments jps|lidar|delta|sota`: the paper's other tables as experiment specs
// (eval/experiment.h) over cached runs (experiment_run.h): our numbers, the paper's where
// references.md gives them, paired CIs and the paper's claims decided by them.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "command_registry.h"
#include "eval_args.h"
#include "experiment_run.h"
#include "flag_checks.h"
#include "preset.h"
#include "rank_output_path.h"
#include "safevln/agent/learned_planner.h"
#include "safevln/cluster/cluster.h"
#include "safevln/core/canvas.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/eval/experiment.h"
#include "safevln/eval/waypoint_figures.h"
#include "train_inputs.h"

namespace safevln::cli {
namespace {

struct PaperArgs {
  EvalArgs eval;
  ExperimentConfig experiment;
  std::string splits = "val_seen,val_unseen,test";  // sota
  std::string ablation_models;    // ablation: <dir>/{m,r,mr}; "" = the shipped models/ablation
  double ablation_dynamic = 0.1;  // ablation: the D-C SR runs
  bool quick = false;
  bool json = false;
};

constexpr int kQuickEpisodes = 90;  // --quick: the first 90 episodes (by id) of each split

using Col = ExperimentColumn;
using Kind = ExperimentColumn::Kind;

Col DecisionMs() {
  return {"decision_ms", "decision ms", "decision_ms_median", Kind::kValue, 2, "ms"};
}
Col EpisodeDecisionMs() {
  return {"episode_ms", "decisions ms / episode", "decision_ms_total", Kind::kValue, 1, "ms"};
}

EvalArgs Agent(const PaperArgs& d, const std::string& safe_vln) {
  EvalArgs a = d.eval;
  a.agent = "etpnav";
  a.etpnav.safe_vln = safe_vln;
  a.run.progress = d.experiment.progress;
  return a;
}

// The paper's ETPNav rows of Tables I and the JPS row (references.md section 9), percent.
nlohmann::json PaperRow(double sr, double spl, double wc, double nc) {
  return {{"sr", sr}, {"spl", spl}, {"wc", wc}, {"nc", nc}};
}

ExperimentSpec JpsSpec(const PaperArgs& d, const LoadedEpisodes& eps) {
  ExperimentSpec s;
  s.name = "jps";
  s.title = "ETPNav, ETPNav w/ JPS and Safe-VLN (" + d.eval.split + ")";
  s.sources = {{d.eval.split, &eps.file, eps.gt ? &*eps.gt : nullptr, eps.scenes}};
  EvalArgs jps = Agent(d, "off");
  jps.etpnav.controller = "jps";
  s.runs = {EvalExperimentRun("etpnav_off", Agent(d, "off"), eps),
            EvalExperimentRun("etpnav_off_jps", jps, eps),
            EvalExperimentRun("etpnav_full", Agent(d, "full"), eps)};
  s.rows = {{{"ETPNav"}, 0, PaperRow(57.1, 49.0, 23.3, 14.0)},
            {{"ETPNav w/ JPS"}, 1, PaperRow(44.8, 26.4, 25.9, 17.3)},
            {{"Safe-VLN"}, 2, PaperRow(57.9, 47.8, 22.8, 4.3)}};
  s.columns = StandardColumns();
  s.columns.push_back(DecisionMs());
  s.columns.push_back(EpisodeDecisionMs());
  s.comparisons = {{1, 2}, {0, 2}, {0, 1}};
  s.claims = {{"Safe-VLN succeeds more often than ETPNav w/ JPS", 1, 2, "sr", ClaimExpect::kHigher},
              {"Safe-VLN's paths are more efficient than ETPNav w/ JPS's (SPL)", 1, 2, "spl",
               ClaimExpect::kHigher},
              {"Safe-VLN collides less than ETPNav w/ JPS (N-C)", 1, 2, "nc", ClaimExpect::kLower},
              {"A Safe-VLN decision takes less time than an ETPNav w/ JPS one", 1, 2, "decision_ms",
               ClaimExpect::kLower},
              {"N-C falls with Safe-VLN", 0, 2, "nc", ClaimExpect::kLower}};
  s.findings = [](const ExperimentResult& r) {
    std::vector<std::string> out;
    auto ratio = [&](const char* key) {
      const auto& j = r.rows[1][key];
      const auto& f = r.rows[2][key];
      return j.is_number() && f.is_number() && f.get<double>() > 0
                 ? j.get<double>() / f.get<double>()
                 : NAN;
    };
    char buf[256];
    std::snprintf(buf, sizeof(buf),
                  "time per decision, ETPNav w/ JPS / Safe-VLN: %.2fx (the paper: 8x); per "
                  "episode: %.2fx",
                  ratio("decision_ms"), ratio("episode_ms"));
    out.push_back(buf);
    return out;
  };
  s.notes =
      "ETPNav w/ JPS: the ETPNav-style agent without Safe-VLN whose low-level controller plans "
      "with JPS on a 50 x 50 egocentric grid projected from depth (`--controller jps`). Decision "
      "ms: per-episode median of a decision's wall time (JPS planning included), averaged; "
      "decisions ms / episode: their sum per episode, averaged. Times are this machine's.";
  return s;
}

ExperimentSpec LidarSpec(const PaperArgs& d, const LoadedEpisodes& eps) {
  ExperimentSpec s;
  s.name = "lidar";
  s.title = "LiDAR kinds and heights of the occupancy mask (Safe-VLN full, " + d.eval.split + ")";
  s.label_headers = {"LiDAR", "height"};
  s.sources = {{d.eval.split, &eps.file, eps.gt ? &*eps.gt : nullptr, eps.scenes}};
  s.runs = {EvalExperimentRun("etpnav_off", Agent(d, "off"), eps)};
  s.rows = {{{"none (Safe-VLN off)", "-"}, 0, {}}};
  s.columns = StandardColumns();
  s.columns.push_back({"p_o", "p_o", "occupied_proportion", Kind::kPercent, 1, ""});
  const struct {
    const char* mask;
    const char* kind;
    const char* height;
  } kMasks[] = {{"2d@1.0", "2-D", "1.0 m"},
                {"2d@1.5", "2-D", "1.5 m"},
                {"3d@1.0", "3-D", "1.0 m"},
                {"3d@1.5", "3-D", "1.5 m"},
                {"2d@1.0+3d@1.0", "2-D + 3-D", "1.0 m"},
                {"2d@1.5+3d@1.5", "2-D + 3-D", "1.5 m"},
                {"2d@1.0+3d@1.5", "2-D + 3-D", "2-D 1.0 m, 3-D 1.5 m"},
                {"2d@1.5+3d@1.0", "2-D + 3-D", "2-D 1.5 m, 3-D 1.0 m"},
                {"2d@0.24", "2-D (released code's height)", "0.24 m"},
                {"2d@0.24,bin=median,unseen=blocked", "2-D, released binning", "0.24 m"}};
  for (const auto& m : kMasks) {
    EvalArgs a = Agent(d, "full");
    a.etpnav.mask = m.mask;
    const int run = static_cast<int>(s.runs.size());
    std::string name = "etpnav_full_mask" + std::string(m.mask);  // a directory name
    std::replace(name.begin(), name.end(), ',', '_');
    std::replace(name.begin(), name.end(), '=', '-');
    s.runs.push_back(
        EvalExperimentRun(m.mask == d.eval.etpnav.mask ? "etpnav_full" : name, a, eps));
    s.rows.push_back({{m.kind, m.height}, run, {}});
    s.comparisons.push_back({0, run});
    s.claims.push_back({std::string("N-C falls with Safe-VLN (") + m.mask + " mask)", 0, run, "nc",
                        ClaimExpect::kLower});
  }
  s.notes =
      "Every masked row is Safe-VLN full (mask + re-selection) with that mask; the first row is "
      "the agent without Safe-VLN. 2-D + 3-D fuses both masks as norm(M_2D + M_3D); in the "
      "mixed-height rows each LiDAR has its own rig at its own height. The two 0.24 m "
      "rows are the released code's height with our binning (the nearest hit per 3 deg row) "
      "and with the released binning (the median of the row's beams, rows without a valid beam "
      "blocked). The paper gives no per-LiDAR values in the references, so no paper column.";
  return s;
}

const double kDeltas[] = {1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1};

std::string DeltaName(double delta) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", delta);
  return buf;
}

ExperimentSpec DeltaSpec(const PaperArgs& d, const LoadedEpisodes& eps) {
  ExperimentSpec s;
  s.name = "delta";
  s.title = "Mask weight delta in H* = norm(H + delta M) (Safe-VLN full, " + d.eval.split + ")";
  s.label_headers = {"delta"};
  s.sources = {{d.eval.split, &eps.file, eps.gt ? &*eps.gt : nullptr, eps.scenes}};
  s.runs = {EvalExperimentRun("etpnav_off", Agent(d, "off"), eps)};
  s.rows = {{{"off"}, 0, {}}};
  s.columns = StandardColumns();
  for (double delta : kDeltas) {
    EvalArgs a = Agent(d, "full");
    a.etpnav.delta = static_cast<float>(delta);
    const int run = static_cast<int>(s.runs.size());
    const bool is_default = a.etpnav.delta == d.eval.etpnav.delta;
    s.runs.push_back(EvalExperimentRun(
        is_default ? "etpnav_full" : "etpnav_full_delta" + DeltaName(delta), a, eps));
    s.rows.push_back({{DeltaName(delta)}, run, {}});
    s.comparisons.push_back({0, run});
  }
  s.claims = {
      {"N-C falls with Safe-VLN at the paper's delta 1e-4", 0, 3, "nc", ClaimExpect::kLower},
      {"SR is not lower with Safe-VLN at delta 1e-4", 0, 3, "sr", ClaimExpect::kNotLower}};
  s.notes =
      "Figure: delta.png / delta.svg (SR, SPL, N-C and W-C against delta, log axis; the "
      "flat red level is the agent without Safe-VLN).";
  return s;
}

// Four panels against delta (log axis) with the off run as a flat series.
void WriteDeltaFigure(const ExperimentResult& r, const std::string& dir) {
  LinePlotConfig pc;
  pc.log_x = true;
  pc.x_label = "delta";
  pc.width = 560;
  pc.height = 360;
  Canvas c(2 * pc.width + 24, 2 * pc.height);  // room for the right panel's legend
  const char* keys[] = {"sr", "spl", "nc", "wc"};
  const char* names[] = {"SR (%)", "SPL (%)", "N-C (%)", "W-C (%)"};
  for (int k = 0; k < 4; ++k) {
    PlotSeries full{"Safe-VLN full", {}, {}, {31, 119, 180}};
    PlotSeries off{"off", {}, {}, {214, 39, 40}};
    for (size_t i = 1; i < r.rows.size(); ++i) {
      const auto& v = r.rows[i][keys[k]];
      if (!v.is_number()) continue;
      full.x.push_back(kDeltas[i - 1]);
      full.y.push_back(v.get<double>());
    }
    if (r.rows[0][keys[k]].is_number()) {
      off.x = {kDeltas[0], kDeltas[5]};
      off.y = {r.rows[0][keys[k]].get<double>(), r.rows[0][keys[k]].get<double>()};
    }
    pc.title = std::string(names[k]) + " vs delta";
    pc.y_label = names[k];
    DrawLinePlot(c, (k % 2) * pc.width, (k / 2) * pc.height, pc, {full, off});
  }
  WriteFigure(dir + "/delta.png", c, FigureFormat::kPng, 150);
  WriteFigure(dir + "/delta.svg", c, FigureFormat::kSvg, 150);
}

std::vector<Col> SotaColumns() {
  std::vector<Col> c = {{"tl", "TL (m)", "path_length", Kind::kValue, 2, "m"},
                        {"ne", "NE (m)", "distance_to_goal", Kind::kValue, 2, "m"},
                        {"osr", "OSR", "oracle_success", Kind::kPercent, 1, ""},
                        {"sr", "SR", "success", Kind::kPercent, 1, ""},
                        {"spl", "SPL", "spl", Kind::kPercent, 1, ""}};
  for (const Col& s : StandardColumns()) {
    if (s.key == "nc" || s.key == "coll_per_m" || s.key == "clean_sr" || s.key == "stuck") {
      c.push_back(s);
    }
  }
  return c;
}

ExperimentSpec SotaSpec(const PaperArgs& d, const std::vector<LoadedEpisodes>& eps,
                        const std::vector<std::string>& splits) {
  ExperimentSpec s;
  s.name = "sota";
  s.title = "The shipped ETPNav-style agent with and without Safe-VLN on every split";
  s.label_headers = {"split", "agent"};
  s.columns = SotaColumns();
  for (size_t k = 0; k < splits.size(); ++k) {
    EvalArgs off = Agent(d, "off"), full = Agent(d, "full");
    off.split = full.split = splits[k];
    s.sources.push_back(
        {splits[k], &eps[k].file, eps[k].gt ? &*eps[k].gt : nullptr, eps[k].scenes});
    const int a = static_cast<int>(s.runs.size());
    s.runs.push_back(EvalExperimentRun("etpnav_off", off, eps[k]));
    s.runs.push_back(EvalExperimentRun("etpnav_full", full, eps[k]));
    s.run_source.insert(s.run_source.end(), {static_cast<int>(k), static_cast<int>(k)});
    const bool unseen = splits[k] == "val_unseen";
    s.rows.push_back({{splits[k], "ETPNav"},
                      a,
                      unseen ? nlohmann::json{{"sr", 57.1}, {"spl", 49.0}, {"nc", 14.0}}
                             : nlohmann::json::object()});
    s.rows.push_back({{splits[k], "+ Safe-VLN"},
                      a + 1,
                      unseen ? nlohmann::json{{"sr", 57.9}, {"spl", 47.8}, {"nc", 4.3}}
                             : nlohmann::json::object()});
    s.comparisons.push_back({a, a + 1});
    s.claims.push_back({"SR is not lower with Safe-VLN (" + splits[k] + ")", a, a + 1, "sr",
                        ClaimExpect::kNotLower});
    s.claims.push_back(
        {"N-C falls with Safe-VLN (" + splits[k] + ")", a, a + 1, "nc", ClaimExpect::kLower});
  }
  s.notes =
      "The paper's values (R2R-CE val_unseen, references section 9) stand beside our "
      "val_unseen rows only; it reports no other split in the references.";
  return s;
}

// The ablation's planners: trained with the mask in their rollouts (M-Use) and/or the
// re-selection loss lambda2 (R-Use), one recipe and seed (docs/experiments.md).
struct AblationPlanner {
  const char* dir;  // under --ablation-models
  bool m_use, r_use;
};
const AblationPlanner kAblationPlanners[] = {
    {"m", true, false}, {"r", false, true}, {"mr", true, true}};
const char* const kAblationValidation[] = {"off", "mask", "reselect", "full"};
constexpr const char* kAblationSplits[] = {"val_seen", "val_unseen"};

const char* Tick(bool on) { return on ? "x" : "-"; }

// Found like the shipped agent's models (beside the executable, SAFEVLN_MODELS, the current
// directory) unless --ablation-models names the directory.
std::string AblationDir(const PaperArgs& d, const AblationPlanner& p) {
  if (!d.ablation_models.empty()) return d.ablation_models + "/" + p.dir;
  return DefaultModelDir(std::string("ablation/") + p.dir, EtpNavModelLayout().files);
}

void CheckAblationModels(const PaperArgs& d) {
  for (const AblationPlanner& p : kAblationPlanners) {
    const std::string dir = AblationDir(d, p);
    const std::string missing = MissingAgentModelFile(dir, EtpNavModelLayout());
    if (!missing.empty()) {
      ThrowInput(dir + "/" + missing, "--ablation-models",
                 "an ablation planner is missing; train it with the command in "
                 "docs/experiments.md");
    }
  }
}

ExperimentSpec AblationSpec(const PaperArgs& d, const std::vector<LoadedEpisodes>& eps) {
  ExperimentSpec s;
  s.name = "ablation";
  s.title = "Ablation: M-Use and R-Use in training and in validation (Safe-VLN parts)";
  s.label_headers = {"train M", "train R", "val M", "val R"};
  for (size_t k = 0; k < eps.size(); ++k) {
    s.sources.push_back(
        {kAblationSplits[k], &eps[k].file, eps[k].gt ? &*eps[k].gt : nullptr, eps[k].scenes});
  }
  const char* short_split[] = {"seen", "unseen"};
  for (int k = 0; k < 2; ++k) {
    const std::string sp = short_split[k];
    s.columns.push_back({"sr_" + sp, "SR " + sp, "success", Kind::kPercent, 1, ""});
    s.columns.push_back({"dcsr_" + sp, "D-C SR " + sp, "success", Kind::kPercent, 1, ""});
    s.columns.push_back({"nc_" + sp, "N-C " + sp, "collision_rate", Kind::kPercent, 1, ""});
  }
  // run index of (planner, validation, split, dynamic)
  std::map<std::tuple<int, int, int, bool>, int> index;
  for (int p = 0; p < 3; ++p) {
    for (int v = 0; v < 4; ++v) {
      for (int k = 0; k < 2; ++k) {
        for (bool dyn : {false, true}) {
          EvalArgs a = Agent(d, kAblationValidation[v]);
          a.split = kAblationSplits[k];
          a.etpnav.agent_model = AblationDir(d, kAblationPlanners[p]);
          a.etpnav.dynamic = dyn ? d.ablation_dynamic : -1.0;
          const std::string name = std::string("abl_") + kAblationPlanners[p].dir + "_" +
                                   kAblationValidation[v] + (dyn ? "_dyn" : "");
          index[{p, v, k, dyn}] = static_cast<int>(s.runs.size());
          s.runs.push_back(EvalExperimentRun(name, a, eps[static_cast<size_t>(k)]));
          s.run_source.push_back(k);
        }
      }
      ExperimentRow row;
      row.labels = {Tick(kAblationPlanners[p].m_use), Tick(kAblationPlanners[p].r_use),
                    Tick(v == 1 || v == 3), Tick(v == 2 || v == 3)};
      row.run = index[{p, v, 1, false}];
      for (int k = 0; k < 2; ++k) {
        const std::string sp = short_split[k];
        row.column_runs["sr_" + sp] = index[{p, v, k, false}];
        row.column_runs["dcsr_" + sp] = index[{p, v, k, true}];
        row.column_runs["nc_" + sp] = index[{p, v, k, false}];
      }
      s.rows.push_back(row);
    }
  }
  for (int p = 0; p < 3; ++p) {
    const std::string trained = kAblationPlanners[p].dir;
    s.claims.push_back(
        {"D-C SR is not lower with M + R in validation (trained " + trained + ", val_unseen)",
         index[{p, 0, 1, true}], index[{p, 3, 1, true}], "dcsr_unseen", ClaimExpect::kNotLower});
    s.claims.push_back({"N-C falls with M + R in validation (trained " + trained + ", val_unseen)",
                        index[{p, 0, 1, false}], index[{p, 3, 1, false}], "nc_unseen",
                        ClaimExpect::kLower});
  }
  for (int p = 0; p < 2; ++p) {
    s.claims.push_back({std::string("Training with M + R: SR not lower than with ") +
                            kAblationPlanners[p].dir + " alone (validated with M + R, val_unseen)",
                        index[{p, 3, 1, false}], index[{2, 3, 1, false}], "sr_unseen",
                        ClaimExpect::kNotLower});
  }
  char notes[640];
  std::snprintf(notes, sizeof(notes),
                "M-Use: the occupancy mask fused into the heatmap (training: in the planner's "
                "rollouts, `train agent --mask`); R-Use: re-selection (training: the "
                "re-selection loss, lambda2 = 0.2; without it `--no-reselect-loss`; "
                "validation: the re-selection navigator). Each planner is one model of a "
                "smaller recipe than the shipped three-model ensemble (docs/experiments.md), "
                "so its SR is lower. D-C SR: SR with dynamic obstacles at probability %g, one "
                "seed. N-C: static runs.",
                d.ablation_dynamic);
  s.notes = notes;
  return s;
}

void Finish(const PaperArgs& d, const ExperimentResult& r) {
  if (!Cluster::Get().is_root()) return;
  if (d.json) {
    std::printf("%s\n", r.ToJson().dump(2).c_str());
  } else {
    std::printf("%s\n", ReadFileBytes(d.experiment.out_dir + "/table.md").c_str());
  }
  std::fprintf(
      stderr, "%d runs computed, %d reused from %s; wrote %s/{table.md,table.csv,results.json}\n",
      r.runs_computed, r.runs_reused, d.experiment.cache_dir.c_str(), d.experiment.out_dir.c_str());
}

void Prepare(PaperArgs& d, CLI::App* c, const std::string& name) {
  if (d.quick && c->count("--max-episodes") == 0) d.eval.run.max_episodes = kQuickEpisodes;
  ApplyPreset(c, &d.eval.etpnav);
  if (c->count("--out") == 0) {
    d.experiment.out_dir = FreeOutputPathOnRanks(
        "out/experiments/" + PresetDirName(name, d.eval.etpnav), OutputKind::kDirectory);
  }
  CheckOutputWritable(d.experiment.out_dir, OutputKind::kDirectory, "--out");
  CheckOutputWritable(d.experiment.cache_dir, OutputKind::kDirectory, "--cache");
  CheckLearnedAgentModels({"etpnav"}, "--agent-model");
  if (name == "ablation" || name == "all") CheckAblationModels(d);
}

ExperimentResult RunNamed(const PaperArgs& d, const std::string& name) {
  if (name == "ablation") {
    std::vector<LoadedEpisodes> eps;
    for (const char* split : kAblationSplits) {
      EvalArgs a = d.eval;
      a.split = split;
      eps.push_back(LoadEvalEpisodes(a));
    }
    return RunExperiment(AblationSpec(d, eps), d.experiment);
  }
  if (name == "sota") {
    const std::vector<std::string> splits = SplitList(d.splits);
    std::vector<LoadedEpisodes> eps;
    for (const std::string& split : splits) {
      EvalArgs a = d.eval;
      a.split = split;
      eps.push_back(LoadEvalEpisodes(a));
    }
    return RunExperiment(SotaSpec(d, eps, splits), d.experiment);
  }
  const LoadedEpisodes eps = LoadEvalEpisodes(d.eval);
  const ExperimentSpec spec = name == "jps"     ? JpsSpec(d, eps)
                              : name == "lidar" ? LidarSpec(d, eps)
                                                : DeltaSpec(d, eps);
  const ExperimentResult r = RunExperiment(spec, d.experiment);
  if (name == "delta" && Cluster::Get().is_root()) WriteDeltaFigure(r, d.experiment.out_dir);
  return r;
}

void RunOne(PaperArgs& d, const std::string& name) { Finish(d, RunNamed(d, name)); }

// A table.md under a heading of the report: its own headings one level down.
std::string Demoted(const std::string& md) {
  std::string out;
  size_t start = 0;
  while (start < md.size()) {
    size_t end = md.find('\n', start);
    if (end == std::string::npos) end = md.size();
    const std::string line = md.substr(start, end - start);
    out += (line.rfind('#', 0) == 0 ? "#" : "") + line + "\n";
    start = end + 1;
  }
  return out;
}

const char* const kAllExperiments[] = {"table1", "jps", "lidar", "delta", "sota", "ablation"};

// Every table into <out>/<name>/, then <out>/report.md: the claims first, then each table.
void RunAll(PaperArgs& d) {
  const std::string root = d.experiment.out_dir;
  std::vector<std::pair<std::string, std::vector<Claim>>> claims;
  std::vector<std::string> disagreements;
  nlohmann::json summary = nlohmann::json::object();
  for (const std::string name : kAllExperiments) {
    PaperArgs one = d;
    one.experiment.out_dir = root + "/" + name;
    if (Cluster::Get().is_root()) std::fprintf(stderr, "[all] %s\n", name.c_str());
    if (name == "table1") {
      claims.emplace_back(name, RunTable1Experiment(one.eval, one.experiment));
    } else {
      const ExperimentResult r = RunNamed(one, name);
      claims.emplace_back(name, r.claims);
      for (const std::string& line : r.disagreements) disagreements.push_back(name + ": " + line);
      summary[name] = r.ToJson();
    }
  }
  if (!Cluster::Get().is_root()) return;
  int reproduced = 0, total = 0;
  std::string lines;
  nlohmann::json all_claims = nlohmann::json::array();
  for (const auto& [name, list] : claims) {
    for (const Claim& c : list) {
      ++total;
      reproduced += c.reproduced;
      lines += "- " + name + ": " + c.Line() + "\n";
      nlohmann::json j = c.ToJson();
      j["experiment"] = name;
      all_claims.push_back(j);
    }
  }
  std::string md = "# safevln: the paper's experiments on this benchmark\n\n";
  md += std::to_string(reproduced) + " of " + std::to_string(total) +
        " claims reproduced (each decided by the 95 % CI of its paired difference).\n\n" + lines;
  if (!disagreements.empty()) {
    md +=
        "\nWhere this benchmark disagrees with the paper (the paper's difference between two "
        "rows has one sign, the whole 95 % CI of ours the other):\n\n";
    for (const std::string& line : disagreements) md += "- " + line + "\n";
  }
  for (const std::string name : kAllExperiments) {
    const std::string dir = root + "/" + name;
    const std::string table = dir + (name == "table1" ? "/table1.md" : "/table.md");
    md += "\n" + Demoted(ReadFileBytes(table));
    if (name == "delta") md += "\n![delta](delta/delta.png)\n";
  }
  WriteFileAtomic(root + "/report.md", md);
  WriteJsonFile(root + "/report.json", {{"claims", all_claims},
                                        {"reproduced", reproduced},
                                        {"claims_total", total},
                                        {"disagreements", disagreements}});
  if (d.json) {
    std::printf("%s\n", nlohmann::json({{"claims", all_claims}}).dump(2).c_str());
  } else {
    std::printf("%s", md.c_str());
  }
  std::fprintf(stderr, "wrote %s/report.md, report.json and {%s}/\n", root.c_str(),
               "table1,jps,lidar,delta,sota,ablation");
}

void AddPaperExperiment(CLI::App* exp, const std::string& name, const std::string& help) {
  auto d = std::make_shared<PaperArgs>();
  d->eval.run.max_episodes = -1;
  CLI::App* c = exp->add_subcommand(name, help);
  if (name == "sota" || name == "all") {
    c->add_option("--splits", d->splits, "Comma-separated benchmark splits of sota")
        ->capture_default_str();
  }
  if (name != "sota" && name != "ablation") {
    c->add_option("--split", d->eval.split, "Benchmark split")->capture_default_str();
  }
  if (name == "ablation" || name == "all") {
    c->add_option("--ablation-models", d->ablation_models,
                  "Directory of the ablation's planners m/, r/ and mr/ (each a `train agent "
                  "--export` directory); default: the shipped models/ablation");
    c->add_option("--ablation-dynamic", d->ablation_dynamic,
                  "Dynamic-obstacle probability of the ablation's D-C SR runs")
        ->capture_default_str()
        ->check(RealRange(0.0, 1.0));
  }
  AddExperimentRunFlags(c, d->eval, "Seed of the runs");
  c->add_option(
      "--out", d->experiment.out_dir,
      "Output directory (default out/experiments/" + name + ", or " + name + "-2, ... when taken)");
  c->add_option("--cache", d->experiment.cache_dir, "Where runs are cached and looked up")
      ->capture_default_str();
  c->add_flag("--quick", d->quick,
              "The first " + std::to_string(kQuickEpisodes) +
                  " episodes (by id) of each split: a few minutes");
  c->add_flag("--json", d->json,
              name == "all"
                  ? "Print {\"claims\": [...]} (every table's claims) instead of the report"
                  : "Print {\"rows\": [...], \"comparisons\": [...], \"claims\": [...]} "
                    "instead of the table");
  c->add_flag(
      "--no-progress", [d](int64_t) { d->experiment.progress = false; }, "No progress bars");
  AddPresetFlag(c, &d->eval.etpnav);
  c->callback([d, c, name] {
    Prepare(*d, c, name);
    if (name == "all") {
      RunAll(*d);
    } else {
      RunOne(*d, name);
    }
  });
}

void AddPaperExperiments(CLI::App& app) {
  CLI::App* exp = GetOrAddSubcommand(app, "experiments", "The paper's experiments as commands");
  AddPaperExperiment(exp, "jps",
                     "ETPNav, ETPNav w/ JPS and Safe-VLN: SR, SPL, W-C, N-C, the collision-aware "
                     "metrics and the time per decision and per episode, with their ratio");
  AddPaperExperiment(exp, "lidar",
                     "Safe-VLN with 2-D, 3-D and 2-D + 3-D LiDAR masks at 1.0 m and 1.5 m, the "
                     "two mixed-height fusions and a 2-D scan at 0.24 m, against the agent "
                     "without Safe-VLN (with p_o)");
  AddPaperExperiment(exp, "delta",
                     "Safe-VLN with delta in {1e-6, ..., 1e-1}: table and a four-panel figure "
                     "(SR, SPL, N-C, W-C against delta)");
  AddPaperExperiment(exp, "sota",
                     "TL, NE, OSR, SR, SPL (and N-C, collision-aware metrics) of the shipped "
                     "agent with and without Safe-VLN on val_seen, val_unseen and test");
  AddPaperExperiment(exp, "ablation",
                     "Planners trained with M-Use, R-Use or both, each validated with none, M, R "
                     "or both, on val_seen and val_unseen: SR, D-C SR and N-C (the paper's 12 "
                     "rows)");
  AddPaperExperiment(
      exp, "all",
      "Every table (table1, jps, lidar, delta, sota, ablation) into <out>/<name>/, then "
      "<out>/report.md: every claim's verdict and every table on one page");
}

const CommandRegistrar kPaperExperiments(41, AddPaperExperiments);

}  // namespace
}  // namespace safevln::cli
