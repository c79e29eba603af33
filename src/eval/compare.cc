#include "safevln/eval/compare.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/rng.h"

namespace safevln {
namespace {

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

// Linear interpolation between order statistics; an infinite neighbour makes the result
// infinite (no inf - inf).
double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(v.size() - 1, lo + 1);
  const double frac = pos - static_cast<double>(lo);
  if (std::isinf(v[lo]) || frac == 0) return v[lo];
  if (std::isinf(v[hi])) return v[hi];
  return v[lo] + (v[hi] - v[lo]) * frac;
}

uint64_t MetricSeed(const CompareConfig& config, const std::string& metric) {
  return DeriveSeed(config.seed, std::hash<std::string>{}(metric)&0xffffffff);
}

// Episode ids present in every document.
std::vector<std::string> SharedIds(const std::vector<const nlohmann::json*>& docs) {
  std::vector<std::string> ids;
  for (const auto& [id, rec] : docs.front()->items()) {
    bool all = true;
    for (const nlohmann::json* d : docs) all = all && d->contains(id);
    if (all) ids.push_back(id);
  }
  return ids;
}

double Value(const nlohmann::json& doc, const std::string& id, const std::string& metric,
             const std::string& name) {
  const nlohmann::json& rec = doc.at(id);
  if (!rec.contains(metric) || !rec[metric].is_number()) {
    ThrowInput(name, "episode " + id + "." + metric, "a number");
  }
  return rec[metric].get<double>();
}

// Per shared episode: static value - mean of the dynamic values.
std::vector<double> PerEpisodeDrops(const std::vector<std::string>& ids, const std::string& metric,
                                    const nlohmann::json& stat,
                                    const std::vector<nlohmann::json>& dynamic,
                                    const std::string& name) {
  std::vector<double> drops;
  for (const std::string& id : ids) {
    double dyn = 0;
    for (size_t k = 0; k < dynamic.size(); ++k) {
      dyn += Value(dynamic[k], id, metric, name + " dynamic run " + std::to_string(k + 1));
    }
    drops.push_back(Value(stat, id, metric, name) - dyn / static_cast<double>(dynamic.size()));
  }
  return drops;
}

}  // namespace

MetricComparison ComparePaired(const std::string& metric, const std::vector<double>& a,
                               const std::vector<double>& b, const CompareConfig& config) {
  SAFEVLN_CHECK(a.size() == b.size());
  MetricComparison c;
  c.metric = metric;
  c.n = a.size();
  if (c.n == 0) return c;
  std::vector<double> d(c.n);
  for (size_t i = 0; i < c.n; ++i) d[i] = b[i] - a[i];
  c.mean_a = Mean(a);
  c.mean_b = Mean(b);
  c.diff = Mean(d);
  Rng rng(MetricSeed(config, metric));
  std::vector<double> boot(config.bootstrap_samples);
  for (double& m : boot) {
    double s = 0;
    for (size_t i = 0; i < c.n; ++i) s += d[rng.UniformInt(c.n)];
    m = s / static_cast<double>(c.n);
  }
  c.ci_low = Percentile(boot, 0.025);
  c.ci_high = Percentile(boot, 0.975);
  // Under H0 (no difference) each paired difference is symmetric around 0: flip signs.
  const double observed = std::abs(c.diff);
  int extreme = 0;
  for (int k = 0; k < config.permutation_samples; ++k) {
    double s = 0;
    for (double x : d) s += rng.Bernoulli(0.5) ? x : -x;
    if (std::abs(s / static_cast<double>(c.n)) >= observed - 1e-12) ++extreme;
  }
  c.p_value = (extreme + 1.0) / (config.permutation_samples + 1.0);
  if (observed == 0) c.p_value = 1.0;
  return c;
}

std::vector<MetricComparison> CompareResults(const nlohmann::json& a, const nlohmann::json& b,
                                             const CompareConfig& config, const std::string& name_a,
                                             const std::string& name_b) {
  std::vector<std::string> ids;
  for (const auto& [id, rec] : a.items()) {
    if (b.contains(id)) ids.push_back(id);
  }
  if (ids.empty()) ThrowInput(name_b, "episode ids", "no episode id is shared with " + name_a);
  std::set<std::string> metrics;
  for (const auto& [key, value] : a[ids.front()].items()) {
    if (value.is_number() && b[ids.front()].contains(key) && b[ids.front()][key].is_number()) {
      metrics.insert(key);
    }
  }
  std::vector<MetricComparison> out;
  for (const std::string& m : metrics) {
    std::vector<double> va, vb;
    for (const std::string& id : ids) {
      if (!a[id].contains(m) || !b[id].contains(m)) continue;
      va.push_back(a[id][m].get<double>());
      vb.push_back(b[id][m].get<double>());
    }
    out.push_back(ComparePaired(m, va, vb, config));
  }
  return out;
}

DropComparison CompareDrops(const std::string& metric, const nlohmann::json& static_a,
                            const std::vector<nlohmann::json>& dynamic_a,
                            const nlohmann::json& static_b,
                            const std::vector<nlohmann::json>& dynamic_b,
                            const CompareConfig& config, const std::string& name_a,
                            const std::string& name_b) {
  if (dynamic_a.empty()) ThrowInput(name_a, "dynamic runs", "at least one run with obstacles");
  if (dynamic_b.empty()) ThrowInput(name_b, "dynamic runs", "at least one run with obstacles");
  std::vector<const nlohmann::json*> docs = {&static_a, &static_b};
  for (const auto& d : dynamic_a) docs.push_back(&d);
  for (const auto& d : dynamic_b) docs.push_back(&d);
  const std::vector<std::string> ids = SharedIds(docs);
  if (ids.empty())
    ThrowInput(name_b, "episode ids", "episodes shared with " + name_a + " and all dynamic runs");
  DropComparison c;
  c.metric = metric;
  c.dynamic_runs_a = dynamic_a.size();
  c.dynamic_runs_b = dynamic_b.size();
  const std::vector<double> da = PerEpisodeDrops(ids, metric, static_a, dynamic_a, name_a);
  const std::vector<double> db = PerEpisodeDrops(ids, metric, static_b, dynamic_b, name_b);
  c.drops = ComparePaired(metric + " drop", da, db, config);
  const double inf = std::numeric_limits<double>::infinity();
  c.ratio = c.drops.mean_a > 0 ? c.drops.mean_b / c.drops.mean_a
                               : std::numeric_limits<double>::quiet_NaN();
  Rng rng(MetricSeed(config, "ratio " + metric));
  const size_t n = ids.size();
  std::vector<double> boot_a(config.bootstrap_samples), boot_b(config.bootstrap_samples);
  std::vector<double> boot_ratio(config.bootstrap_samples);
  for (int k = 0; k < config.bootstrap_samples; ++k) {
    double sa = 0, sb = 0;
    for (size_t i = 0; i < n; ++i) {
      const size_t j = rng.UniformInt(n);
      sa += da[j];
      sb += db[j];
    }
    boot_a[k] = sa / static_cast<double>(n);
    boot_b[k] = sb / static_cast<double>(n);
    boot_ratio[k] = boot_a[k] > 0 ? boot_b[k] / boot_a[k] : inf;
  }
  c.drop_a_ci_low = Percentile(boot_a, 0.025);
  c.drop_a_ci_high = Percentile(boot_a, 0.975);
  c.drop_b_ci_low = Percentile(boot_b, 0.025);
  c.drop_b_ci_high = Percentile(boot_b, 0.975);
  c.ratio_ci_low = Percentile(boot_ratio, 0.025);
  c.ratio_ci_high = Percentile(boot_ratio, 0.975);
  return c;
}

std::string DropTable(const DropComparison& d, const std::string& name_a,
                      const std::string& name_b) {
  const MetricComparison& m = d.drops;
  std::ostringstream s;
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "| %s drop under dynamic obstacles | n | %s (%zu run%s) | %s (%zu run%s) | "
                "diff (B-A) | 95%% CI | p | ratio B/A | 95%% CI |\n"
                "|---|---|---|---|---|---|---|---|---|\n",
                d.metric.c_str(), name_a.c_str(), d.dynamic_runs_a,
                d.dynamic_runs_a == 1 ? "" : "s", name_b.c_str(), d.dynamic_runs_b,
                d.dynamic_runs_b == 1 ? "" : "s");
  s << buf;
  std::snprintf(buf, sizeof(buf),
                "| points | %zu | %.1f [%.1f, %.1f] | %.1f [%.1f, %.1f] | %+.1f | [%+.1f, %+.1f] | "
                "%.4f | %.2f | [%.2f, %.2f] |\n",
                m.n, 100 * m.mean_a, 100 * d.drop_a_ci_low, 100 * d.drop_a_ci_high, 100 * m.mean_b,
                100 * d.drop_b_ci_low, 100 * d.drop_b_ci_high, 100 * m.diff, 100 * m.ci_low,
                100 * m.ci_high, m.p_value, d.ratio, d.ratio_ci_low, d.ratio_ci_high);
  s << buf
    << "\nDrop = static - dynamic per episode (dynamic runs averaged), in points; paired "
       "bootstrap CIs over episodes; p from a sign-flip permutation test on the per-episode "
       "drop differences; ratio bounds of inf mean A's drop was <= 0 in over 2.5 % of "
       "resamples.\n";
  return s.str();
}

nlohmann::json DropJson(const DropComparison& d) {
  auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
  const MetricComparison& m = d.drops;
  return {{"metric", d.metric},
          {"n", m.n},
          {"dynamic_runs_a", d.dynamic_runs_a},
          {"dynamic_runs_b", d.dynamic_runs_b},
          {"drop_a", m.mean_a},
          {"drop_a_ci95", {d.drop_a_ci_low, d.drop_a_ci_high}},
          {"drop_b", m.mean_b},
          {"drop_b_ci95", {d.drop_b_ci_low, d.drop_b_ci_high}},
          {"diff", m.diff},
          {"diff_ci95", {m.ci_low, m.ci_high}},
          {"p_value", m.p_value},
          {"ratio", num(d.ratio)},
          {"ratio_ci95", {num(d.ratio_ci_low), num(d.ratio_ci_high)}}};
}

std::string ComparisonTable(const std::vector<MetricComparison>& rows, const std::string& name_a,
                            const std::string& name_b) {
  std::ostringstream s;
  s << "| metric | n | " << name_a << " | " << name_b << " | diff (B-A) | 95% CI | p |\n"
    << "|---|---|---|---|---|---|---|\n";
  char buf[256];
  for (const MetricComparison& c : rows) {
    std::snprintf(buf, sizeof(buf),
                  "| %s | %zu | %.4f | %.4f | %+.4f | [%+.4f, %+.4f] | %.4f%s |\n",
                  c.metric.c_str(), c.n, c.mean_a, c.mean_b, c.diff, c.ci_low, c.ci_high, c.p_value,
                  c.p_value < 0.05 ? " *" : "");
    s << buf;
  }
  s << "\nPaired bootstrap (percentile) CI; p from a two-sided sign-flip permutation test; "
       "* = p < 0.05.\n";
  return s.str();
}

nlohmann::json ComparisonJson(const std::vector<MetricComparison>& rows) {
  nlohmann::json j = nlohmann::json::object();
  for (const MetricComparison& c : rows) {
    j[c.metric] = {{"n", c.n},
                   {"mean_a", c.mean_a},
                   {"mean_b", c.mean_b},
                   {"diff", c.diff},
                   {"ci95", {c.ci_low, c.ci_high}},
                   {"p_value", c.p_value}};
  }
  return j;
}

}  // namespace safevln
