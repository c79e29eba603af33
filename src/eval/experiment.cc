#include "safevln/eval/experiment.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>

#include "safevln/cluster/cluster.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/json_number.h"
#include "safevln/core/number_text.h"

namespace safevln {
namespace {

using Kind = ExperimentColumn::Kind;

double Scale(const ExperimentColumn& c) { return c.kind == Kind::kPercent ? 100.0 : 1.0; }
std::string Unit(const ExperimentColumn& c) { return c.kind == Kind::kPercent ? "points" : c.unit; }

double Aggregate(const ExperimentColumn& c, const nlohmann::json& doc,
                 const std::vector<std::string>& ids) {
  if (c.kind == Kind::kCollisionsPerMetre) return CollisionsPerMetreOf(doc, ids);
  return Scale(c) * MeanIgnoringNan(EpisodeValues(doc, ids, c.field));
}

std::string CsvCell(const nlohmann::json& v) {
  if (v.is_number()) return ExactNumber(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return "";
}

const ExperimentColumn& ColumnByKey(const ExperimentSpec& spec, const std::string& key) {
  for (const ExperimentColumn& c : spec.columns) {
    if (c.key == key) return c;
  }
  throw ConfigError("experiment." + spec.name, "no column '" + key + "'");
}

int SourceOf(const ExperimentSpec& spec, int run) {
  return spec.run_source.empty() ? 0 : spec.run_source[static_cast<size_t>(run)];
}

void Validate(const ExperimentSpec& spec) {
  const std::string field = "experiment." + spec.name;
  const int runs = static_cast<int>(spec.runs.size());
  if (spec.sources.empty()) throw ConfigError(field, "no episode source");
  if (!spec.run_source.empty() && spec.run_source.size() != spec.runs.size()) {
    throw ConfigError(field, "run_source must name the source of every run");
  }
  for (int s : spec.run_source) {
    if (s < 0 || s >= static_cast<int>(spec.sources.size())) throw ConfigError(field, "source");
  }
  std::set<std::string> names;
  for (const ExperimentRun& r : spec.runs) {
    if (!names.insert(r.name).second) throw ConfigError(field, "two runs named " + r.name);
  }
  auto check_run = [&](int r) {
    if (r < 0 || r >= runs) throw ConfigError(field, "run index " + std::to_string(r));
  };
  for (const ExperimentRow& row : spec.rows) {
    check_run(row.run);
    for (const auto& [key, run] : row.column_runs) {
      check_run(run);
      ColumnByKey(spec, key);
    }
    if (row.labels.size() != spec.label_headers.size()) throw ConfigError(field, "row labels");
  }
  auto check_pair = [&](int a, int b) {
    check_run(a);
    check_run(b);
    if (SourceOf(spec, a) != SourceOf(spec, b)) {
      throw ConfigError(field, "a comparison pairs runs on different episodes");
    }
  };
  for (const auto& [a, b] : spec.comparisons) check_pair(a, b);
  for (const ExperimentClaim& c : spec.claims) {
    check_pair(c.run_a, c.run_b);
    ColumnByKey(spec, c.column);
  }
}

MetricComparison Paired(const ExperimentColumn& c, const nlohmann::json& a, const nlohmann::json& b,
                        const std::vector<std::string>& ids, const CompareConfig& config) {
  return ComparePaired(c.key, EpisodeValues(a, ids, c.field), EpisodeValues(b, ids, c.field),
                       config);
}

bool AnyPaperValue(const ExperimentSpec& spec, const std::string& key) {
  for (const ExperimentRow& r : spec.rows) {
    if (r.paper.contains(key)) return true;
  }
  return false;
}

std::string Markdown(const ExperimentSpec& spec, const ExperimentResult& out,
                     const std::vector<size_t>& episodes, const CompareConfig& compare) {
  std::ostringstream md;
  md << "# " << spec.title << "\n\n";
  for (size_t s = 0; s < spec.sources.size(); ++s) {
    md << (s ? ", " : "") << episodes[s] << " episodes"
       << (spec.sources.size() > 1 ? " (" + spec.sources[s].name + ")" : "");
  }
  md << ". Rates in %; coll./m = colliding steps per metre travelled; \"-\" = undefined or "
        "not reported.\n\n|";
  std::string rule = "|";
  for (const std::string& h : spec.label_headers) {
    md << " " << h << " |";
    rule += "---|";
  }
  for (const ExperimentColumn& c : spec.columns) {
    md << " " << c.header << " |";
    rule += "---|";
  }
  for (const ExperimentColumn& c : spec.columns) {
    if (!AnyPaperValue(spec, c.key)) continue;
    md << " paper " << c.header << " |";
    rule += "---|";
  }
  md << "\n" << rule << "\n";
  for (size_t i = 0; i < spec.rows.size(); ++i) {
    const nlohmann::json& row = out.rows[i];
    md << "|";
    for (const std::string& l : spec.rows[i].labels) md << " " << l << " |";
    for (const ExperimentColumn& c : spec.columns)
      md << " " << TableCell(row[c.key], c.digits) << " |";
    for (const ExperimentColumn& c : spec.columns) {
      if (!AnyPaperValue(spec, c.key)) continue;
      const std::string key = "paper_" + c.key;  // rows without the paper's value lack the key
      md << " " << TableCell(row.contains(key) ? row[key] : nlohmann::json(), c.digits) << " |";
    }
    md << "\n";
  }
  if (!out.comparisons.empty()) {
    md << "\n## Paired differences (b - a) over the episodes\n\n"
       << "| a | b | metric | a value | b value | b - a | 95 % CI | p "
          "|\n|---|---|---|---|---|---|---|---|\n";
    for (const nlohmann::json& c : out.comparisons) {
      const int d = ColumnByKey(spec, c["metric"].get<std::string>()).digits + 1;
      md << "| " << c["a"].get<std::string>() << " | " << c["b"].get<std::string>() << " | "
         << c["metric"].get<std::string>() << " | " << TableCell(c["a_value"], d - 1) << " | "
         << TableCell(c["b_value"], d - 1) << " | " << TableCell(c["diff"], d) << " | ["
         << TableCell(c["ci"][0], d) << ", " << TableCell(c["ci"][1], d) << "] | "
         << TableCell(c["p"], 4) << " |\n";
    }
  }
  if (!out.claims.empty()) {
    md << "\n## The paper's claims on this benchmark\n\n";
    for (const Claim& c : out.claims) md << "- " << c.Line() << "\n";
  }
  if (!out.findings.empty()) {
    md << "\n## Findings\n\n";
    for (const std::string& f : out.findings) md << "- " << f << "\n";
  }
  if (!out.disagreements.empty()) {
    md << "\n## Where this benchmark disagrees with the paper\n\n";
    for (const std::string& f : out.disagreements) md << "- " << f << "\n";
  }
  md << "\nCIs: percentile bootstrap (" << compare.bootstrap_samples
     << " resamples) of the paired per-episode differences; p: two-sided sign-flip permutation "
        "test ("
     << compare.permutation_samples
     << " permutations). A claim is reproduced when its CI lies on its side of 0 (\"lower\", "
        "\"higher\") or does not lie wholly on the other side (\"not lower\", \"not higher\"). "
        "The table's coll./m is the ratio of the sums over the episodes; its paired differences "
        "compare the per-episode ratios, whose mean differs.\n";
  if (!spec.notes.empty()) md << "\n" << spec.notes << "\n";
  return md.str();
}

// The rows that show run `run` (a row's own run, not the runs its columns borrow).
std::vector<const ExperimentRow*> RowsOfRun(const ExperimentSpec& spec, int run) {
  std::vector<const ExperimentRow*> out;
  for (const ExperimentRow& r : spec.rows) {
    if (r.run == run && r.column_runs.empty()) out.push_back(&r);
  }
  return out;
}

std::string Label(const ExperimentRow& r) {
  std::string out;
  for (const std::string& l : r.labels) out += (out.empty() ? "" : " ") + l;
  return out;
}

using PairedMap = std::map<std::tuple<int, int, std::string>, MetricComparison>;

std::vector<std::string> Disagreements(const ExperimentSpec& spec, const PairedMap& paired) {
  std::vector<std::string> out;
  for (const auto& [a, b] : spec.comparisons) {
    for (const ExperimentColumn& c : spec.columns) {
      for (const ExperimentRow* ra : RowsOfRun(spec, a)) {
        for (const ExperimentRow* rb : RowsOfRun(spec, b)) {
          if (!ra->paper.contains(c.key) || !rb->paper.contains(c.key)) continue;
          const double paper = rb->paper[c.key].get<double>() - ra->paper[c.key].get<double>();
          const MetricComparison& m = paired.at({a, b, c.key});
          const double k = Scale(c), lo = k * m.ci_low, hi = k * m.ci_high;
          if (!((paper > 0 && hi < 0) || (paper < 0 && lo > 0))) continue;
          char buf[320];
          std::snprintf(buf, sizeof(buf),
                        "%s, %s against %s: ours %+.*f [%+.*f, %+.*f], the paper's %+.*f",
                        c.header.c_str(), Label(*rb).c_str(), Label(*ra).c_str(), c.digits + 1,
                        k * m.diff, c.digits + 1, lo, c.digits + 1, hi, c.digits + 1, paper);
          out.push_back(buf);
        }
      }
    }
  }
  return out;
}

std::string Csv(const ExperimentSpec& spec, const ExperimentResult& out) {
  std::ostringstream csv;
  std::vector<std::string> keys;
  for (const std::string& h : spec.label_headers) keys.push_back(h);
  keys.push_back("episodes");
  for (const ExperimentColumn& c : spec.columns) keys.push_back(c.key);
  for (const ExperimentColumn& c : spec.columns) {
    if (AnyPaperValue(spec, c.key)) keys.push_back("paper_" + c.key);
  }
  for (size_t k = 0; k < keys.size(); ++k) csv << (k ? "," : "") << keys[k];
  csv << "\n";
  for (const nlohmann::json& row : out.rows) {
    for (size_t k = 0; k < keys.size(); ++k) {
      csv << (k ? "," : "") << CsvCell(row.contains(keys[k]) ? row[keys[k]] : nlohmann::json());
    }
    csv << "\n";
  }
  return csv.str();
}

}  // namespace

nlohmann::json ExperimentResult::ToJson() const {
  nlohmann::json c = nlohmann::json::array();
  for (const Claim& claim : claims) c.push_back(claim.ToJson());
  return {{"rows", rows},
          {"comparisons", comparisons},
          {"claims", c},
          {"findings", findings},
          {"disagreements", disagreements}};
}

std::vector<ExperimentColumn> StandardColumns() {
  using K = Kind;
  return {{"sr", "SR", "success", K::kPercent, 1, ""},
          {"spl", "SPL", "spl", K::kPercent, 1, ""},
          {"wc", "W-C", "waypoint_collision", K::kPercent, 1, ""},
          {"nc", "N-C", "collision_rate", K::kPercent, 1, ""},
          {"coll_per_m", "coll./m", "collisions_per_m", K::kCollisionsPerMetre, 2, "per m"},
          {"clean_sr", "clean SR", "clean_success", K::kPercent, 1, ""},
          {"stuck", "stuck", "stuck", K::kPercent, 1, ""}};
}

ExperimentResult RunExperiment(const ExperimentSpec& spec, const ExperimentConfig& config) {
  Validate(spec);
  config.compare.Validate();
  ExperimentResult out;
  const std::string tag = "[" + spec.name + "]";
  for (size_t i = 0; i < spec.runs.size(); ++i) {
    const ExperimentSource& src = spec.sources[static_cast<size_t>(SourceOf(spec, int(i)))];
    bool reused = false;
    out.docs.push_back(CachedRunResults(spec.runs[i], *src.episodes, src.gt, src.scenes,
                                        config.cache_dir, tag, config.progress, &reused));
    (reused ? out.runs_reused : out.runs_computed)++;
  }
  if (!Cluster::Get().is_root()) return out;  // rank 0 makes the table

  // Each source's runs are paired over the episodes they all hold.
  std::vector<std::vector<std::string>> ids(spec.sources.size());
  std::vector<size_t> episodes(spec.sources.size());
  for (size_t s = 0; s < spec.sources.size(); ++s) {
    std::vector<NamedResults> named;
    for (size_t i = 0; i < spec.runs.size(); ++i) {
      if (SourceOf(spec, int(i)) == int(s)) named.push_back({spec.runs[i].name, out.docs[i]});
    }
    std::vector<const NamedResults*> all;
    for (const NamedResults& n : named) all.push_back(&n);
    if (!all.empty()) ids[s] = PairedEpisodeIds(all, false);
    episodes[s] = ids[s].size();
  }
  auto ids_of = [&](int run) -> const std::vector<std::string>& {
    return ids[static_cast<size_t>(SourceOf(spec, run))];
  };
  for (const ExperimentRow& r : spec.rows) {
    nlohmann::json row = nlohmann::json::object();
    for (size_t k = 0; k < r.labels.size(); ++k) row[spec.label_headers[k]] = r.labels[k];
    row["run"] = spec.runs[static_cast<size_t>(r.run)].name;
    row["episodes"] = ids_of(r.run).size();
    for (const ExperimentColumn& c : spec.columns) {
      const auto other = r.column_runs.find(c.key);
      const int run = other == r.column_runs.end() ? r.run : other->second;
      row[c.key] = FiniteOrNull(Aggregate(c, out.docs[static_cast<size_t>(run)], ids_of(run)));
    }
    for (const auto& [key, value] : r.paper.items()) row["paper_" + key] = value;
    out.rows.push_back(row);
  }
  // Every paired comparison the table and the claims need, each once, on all cores (each is
  // deterministic on its own, so the order of computing them does not matter).
  PairedMap paired;
  for (const auto& [a, b] : spec.comparisons) {
    for (const ExperimentColumn& c : spec.columns) paired[{a, b, c.key}];
  }
  for (const ExperimentClaim& cl : spec.claims) paired[{cl.run_a, cl.run_b, cl.column}];
  std::vector<std::pair<const std::tuple<int, int, std::string>, MetricComparison>*> jobs;
  for (auto& entry : paired) jobs.push_back(&entry);
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t j = next++; j < jobs.size(); j = next++) {
      const auto& [a, b, key] = jobs[j]->first;
      jobs[j]->second = Paired(ColumnByKey(spec, key), out.docs[size_t(a)], out.docs[size_t(b)],
                               ids_of(a), config.compare);
    }
  };
  std::vector<std::thread> pool;
  const unsigned threads = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  for (const auto& [a, b] : spec.comparisons) {
    for (const ExperimentColumn& c : spec.columns) {
      const MetricComparison& m = paired.at({a, b, c.key});
      const double k = Scale(c);
      out.comparisons.push_back({{"a", spec.runs[size_t(a)].name},
                                 {"b", spec.runs[size_t(b)].name},
                                 {"metric", c.key},
                                 {"a_value", FiniteOrNull(k * m.mean_a)},
                                 {"b_value", FiniteOrNull(k * m.mean_b)},
                                 {"diff", FiniteOrNull(k * m.diff)},
                                 {"ci", {FiniteOrNull(k * m.ci_low), FiniteOrNull(k * m.ci_high)}},
                                 {"p", FiniteOrNull(m.p_value)},
                                 {"n", m.n}});
    }
  }
  for (const ExperimentClaim& cl : spec.claims) {
    const ExperimentColumn& c = ColumnByKey(spec, cl.column);
    const MetricComparison& m = paired.at({cl.run_a, cl.run_b, cl.column});
    out.claims.push_back(ClaimFromComparison(cl.claim, cl.expect, m, Scale(c), Unit(c)));
  }
  if (spec.findings) out.findings = spec.findings(out);
  out.disagreements = Disagreements(spec, paired);
  MakeDirs(config.out_dir);
  WriteFileAtomic(config.out_dir + "/table.md", Markdown(spec, out, episodes, config.compare));
  WriteFileAtomic(config.out_dir + "/table.csv", Csv(spec, out));
  nlohmann::json records = nlohmann::json::object();
  for (const ExperimentRun& r : spec.runs) records[r.name] = r.record;
  nlohmann::json doc = out.ToJson();
  doc["experiment"] = spec.name;
  doc["runs"] = records;
  doc["episodes"] = episodes;
  WriteJsonFile(config.out_dir + "/results.json", doc);
  return out;
}

}  // namespace safevln
