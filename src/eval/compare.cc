#include "safevln/eval/compare.h"

#include <algorithm>
#include <cmath>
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

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (v[hi] - v[lo]) * (pos - static_cast<double>(lo));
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
  Rng rng(DeriveSeed(config.seed, std::hash<std::string>{}(metric) & 0xffffffff));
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
                                             const CompareConfig& config,
                                             const std::string& name_a,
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

std::string ComparisonTable(const std::vector<MetricComparison>& rows, const std::string& name_a,
                            const std::string& name_b) {
  std::ostringstream s;
  s << "| metric | n | " << name_a << " | " << name_b << " | diff (B-A) | 95% CI | p |\n"
    << "|---|---|---|---|---|---|---|\n";
  char buf[256];
  for (const MetricComparison& c : rows) {
    std::snprintf(buf, sizeof(buf), "| %s | %zu | %.4f | %.4f | %+.4f | [%+.4f, %+.4f] | %.4f%s |\n",
                  c.metric.c_str(), c.n, c.mean_a, c.mean_b, c.diff, c.ci_low, c.ci_high,
                  c.p_value, c.p_value < 0.05 ? " *" : "");
    s << buf;
  }
  s << "\nPaired bootstrap (percentile) CI; p from a two-sided sign-flip permutation test; "
       "* = p < 0.05.\n";
  return s.str();
}

nlohmann::json ComparisonJson(const std::vector<MetricComparison>& rows) {
  nlohmann::json j = nlohmann::json::object();
  for (const MetricComparison& c : rows) {
    j[c.metric] = {{"n", c.n}, {"mean_a", c.mean_a}, {"mean_b", c.mean_b}, {"diff", c.diff},
                   {"ci95", {c.ci_low, c.ci_high}}, {"p_value", c.p_value}};
  }
  return j;
}

}  // namespace safevln
