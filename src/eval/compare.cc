#include "safevln/eval/compare.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/json_number.h"
#include "safevln/core/number_text.h"
#include "safevln/core/rng.h"
#include "safevln/eval/experiment_runs.h"
#include "safevln/eval/metrics.h"

namespace safevln {
namespace {

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

}  // namespace

double Percentile(std::vector<double> v, double q) {
  SAFEVLN_CHECK(!v.empty());
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(v.size() - 1, lo + 1);
  const double frac = pos - static_cast<double>(lo);
  if (std::isinf(v[lo]) || frac == 0) return v[lo];
  if (std::isinf(v[hi])) return v[hi];
  return v[lo] + (v[hi] - v[lo]) * frac;
}

namespace {

uint64_t MetricSeed(const CompareConfig& config, const std::string& metric) {
  return DeriveSeed(config.seed, std::hash<std::string>{}(metric)&0xffffffff);
}

// Means of `samples` bootstrap resamples of paired series: every resample draws one set of
// indices and applies it to every series, so statistics of different series stay paired.
std::vector<std::vector<double>> BootstrapMeans(
    const std::vector<const std::vector<double>*>& series, int samples, Rng& rng) {
  const size_t n = series.front()->size();
  std::vector<std::vector<double>> means(series.size(), std::vector<double>(samples));
  std::vector<double> sums(series.size());
  for (int k = 0; k < samples; ++k) {
    std::fill(sums.begin(), sums.end(), 0.0);
    for (size_t i = 0; i < n; ++i) {
      const size_t j = rng.UniformInt(n);
      for (size_t s = 0; s < series.size(); ++s) sums[s] += (*series[s])[j];
    }
    for (size_t s = 0; s < series.size(); ++s) means[s][k] = sums[s] / static_cast<double>(n);
  }
  return means;
}

// Two-sided sign-flip permutation test of mean(d) = 0: under H0 (no difference) each paired
// difference is symmetric around 0.
double SignFlipP(const std::vector<double>& d, int permutations, Rng& rng) {
  const double observed = std::abs(Mean(d));
  if (observed == 0) return 1.0;
  int extreme = 0;
  for (int k = 0; k < permutations; ++k) {
    double s = 0;
    for (double x : d) s += rng.Bernoulli(0.5) ? x : -x;
    if (std::abs(s / static_cast<double>(d.size())) >= observed - 1e-12) ++extreme;
  }
  return (extreme + 1.0) / (permutations + 1.0);
}

// Fields that are a number in at least one of the episodes `ids` of `doc`.
std::set<std::string> NumericFields(const nlohmann::json& doc,
                                    const std::vector<std::string>& ids) {
  std::set<std::string> fields;
  for (const std::string& id : ids) {
    for (const auto& [key, value] : doc[id].items()) {
      if (value.is_number()) fields.insert(key);
    }
  }
  return fields;
}

// The episode's value of `metric`; nullopt when absent or null (NaN is written as null).
std::optional<double> OptionalValue(const NamedResults& doc, const std::string& id,
                                    const std::string& metric) {
  const nlohmann::json& rec = doc.results.at(id);
  const auto it = rec.find(metric);
  if (it == rec.end() || it->is_null()) return std::nullopt;
  if (!it->is_number()) {
    ThrowInput(doc.name, "episode " + id + "." + metric,
               "expected a number (or null), got a " + std::string(it->type_name()));
  }
  return it->get<double>();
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
                                    const NamedResults& stat,
                                    const std::vector<NamedResults>& dynamic) {
  std::vector<double> drops;
  for (const std::string& id : ids) {
    double dyn = 0;
    for (const NamedResults& d : dynamic) dyn += Value(d.results, id, metric, d.name);
    drops.push_back(Value(stat.results, id, metric, stat.name) -
                    dyn / static_cast<double>(dynamic.size()));
  }
  return drops;
}

// Means of 0/1 episodes over seeds are fractions like 1/3, whose float sums leave ~1e-17
// where the exact drop is 0: below this a drop counts as none.
constexpr double kNoDrop = 1e-9;

bool HasBlockingEvent(const nlohmann::json& episode) {
  const auto it = episode.find("dynamic_route_increase_m");
  if (it == episode.end() || !it->is_array()) return false;
  for (const auto& inc : *it) {
    if (inc.is_null() || (inc.is_number() && inc.get<double>() > kBlockingRouteIncreaseM)) {
      return true;
    }
  }
  return false;
}

DropSources SourcesOf(const std::vector<std::string>& ids, const std::string& metric,
                      const NamedResults& stat, const std::vector<NamedResults>& dynamic) {
  DropSources s;
  for (const NamedResults& d : dynamic) {
    for (const std::string& id : ids) {
      const nlohmann::json& e = d.results.at(id);
      const double change =
          Value(d.results, id, metric, d.name) - Value(stat.results, id, metric, stat.name);
      const bool blocking = HasBlockingEvent(e);
      ++s.runs;
      s.recorded += e.contains("dynamic_route_increase_m");
      s.blocking += blocking;
      if (change < -kNoDrop) ++(blocking ? s.lost_blocking : s.lost_other);
      if (change > kNoDrop) ++s.gained;
    }
  }
  return s;
}

const char* const kDropMetrics[] = {"success", "oracle_success", "spl", "ndtw", "sdtw"};

std::string SourcesTable(const DropComparison& d, const std::string& name_a,
                         const std::string& name_b) {
  const DropSources& a = d.sources_a;
  const DropSources& b = d.sources_b;
  std::ostringstream s;
  s << "| episode runs with obstacles | " << name_a << " | " << name_b << " |\n|---|---|---|\n"
    << "| all | " << a.runs << " | " << b.runs << " |\n"
    << "| with route records | " << a.recorded << " | " << b.recorded << " |\n"
    << "| an event lengthened the route by > " << kBlockingRouteIncreaseM << " m | " << a.blocking
    << " | " << b.blocking << " |\n"
    << "| lost, with such an event | " << a.lost_blocking << " | " << b.lost_blocking << " |\n"
    << "| lost, without | " << a.lost_other << " | " << b.lost_other << " |\n"
    << "| gained | " << a.gained << " | " << b.gained << " |\n"
    << "\nLost / gained: the run's " << d.metric
    << " is lower / higher than without obstacles. The route is the agent's shortest path to "
       "the goal when the person appeared (a cut-off route counts as lengthened).\n";
  return s.str();
}

nlohmann::json SourcesJson(const DropSources& s) {
  return {{"runs", s.runs},
          {"recorded", s.recorded},
          {"blocking", s.blocking},
          {"lost_blocking", s.lost_blocking},
          {"lost_other", s.lost_other},
          {"gained", s.gained}};
}

}  // namespace

void CompareConfig::Validate() const {
  const std::string min = ">= " + std::to_string(kMinResamples);
  if (bootstrap_samples < kMinResamples) throw ConfigError("compare.bootstrap_samples", min);
  if (permutation_samples < kMinResamples) throw ConfigError("compare.permutation_samples", min);
}

MetricComparison ComparePaired(const std::string& metric, const std::vector<double>& a,
                               const std::vector<double>& b, const CompareConfig& config) {
  SAFEVLN_CHECK(a.size() == b.size());
  config.Validate();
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
  const std::vector<double> boot = BootstrapMeans({&d}, config.bootstrap_samples, rng).front();
  c.ci_low = Percentile(boot, 0.025);
  c.ci_high = Percentile(boot, 0.975);
  c.p_value = SignFlipP(d, config.permutation_samples, rng);
  return c;
}

std::vector<MetricComparison> CompareResults(const NamedResults& a, const NamedResults& b,
                                             const CompareConfig& config) {
  config.Validate();
  const std::vector<std::string> ids = PairedEpisodeIds({&a, &b}, config.common_subset);
  const std::set<std::string> in_a = NumericFields(a.results, ids);
  const std::set<std::string> in_b = NumericFields(b.results, ids);
  std::set<std::string> metrics = in_a;
  metrics.insert(in_b.begin(), in_b.end());
  std::vector<MetricComparison> out;
  for (const std::string& m : metrics) {
    std::vector<double> va, vb;
    for (const std::string& id : ids) {
      const std::optional<double> x = OptionalValue(a, id, m);
      const std::optional<double> y = OptionalValue(b, id, m);
      if (!x || !y) continue;
      va.push_back(*x);
      vb.push_back(*y);
    }
    // Every value was checked above; a metric only one run reports has nothing to pair.
    if (in_a.count(m) && in_b.count(m)) out.push_back(ComparePaired(m, va, vb, config));
  }
  return out;
}

MetricComparison ComparePairedMeans(const std::string& field, const std::vector<NamedResults>& a,
                                    const std::vector<NamedResults>& b,
                                    const CompareConfig& config) {
  if (a.empty() || b.empty()) throw ConfigError("compare.runs", "each side needs a run");
  std::vector<const NamedResults*> all;
  for (const auto& d : a) all.push_back(&d);
  for (const auto& d : b) all.push_back(&d);
  const std::vector<std::string> ids = PairedEpisodeIds(all, config.common_subset);
  auto means = [&](const std::vector<NamedResults>& side) {
    std::vector<const nlohmann::json*> docs;
    for (const auto& d : side) docs.push_back(&d.results);
    return MeanOverRuns(docs, ids, field);
  };
  return ComparePaired(field, means(a), means(b), config);
}

DropComparison CompareDrops(const std::string& metric, const NamedResults& static_a,
                            const std::vector<NamedResults>& dynamic_a,
                            const NamedResults& static_b,
                            const std::vector<NamedResults>& dynamic_b,
                            const CompareConfig& config) {
  config.Validate();
  if (std::find(std::begin(kDropMetrics), std::end(kDropMetrics), metric) ==
      std::end(kDropMetrics)) {
    throw ConfigError("compare.drop_metric", "success, oracle_success, spl, ndtw or sdtw");
  }
  if (dynamic_a.empty()) {
    ThrowInput(static_a.name, "dynamic runs", "at least one run of this agent with obstacles");
  }
  if (dynamic_b.empty()) {
    ThrowInput(static_b.name, "dynamic runs", "at least one run of this agent with obstacles");
  }
  std::vector<const NamedResults*> docs = {&static_a, &static_b};
  for (const auto& d : dynamic_a) docs.push_back(&d);
  for (const auto& d : dynamic_b) docs.push_back(&d);
  const std::vector<std::string> ids = PairedEpisodeIds(docs, config.common_subset);
  DropComparison c;
  c.metric = metric;
  c.dynamic_runs_a = dynamic_a.size();
  c.dynamic_runs_b = dynamic_b.size();
  const std::vector<double> da = PerEpisodeDrops(ids, metric, static_a, dynamic_a);
  const std::vector<double> db = PerEpisodeDrops(ids, metric, static_b, dynamic_b);
  std::vector<double> d(ids.size());
  for (size_t i = 0; i < d.size(); ++i) d[i] = db[i] - da[i];
  MetricComparison& m = c.drops;
  m.metric = metric + " drop";
  m.n = ids.size();
  m.mean_a = Mean(da);
  m.mean_b = Mean(db);
  m.diff = Mean(d);
  auto ratio = [](double a, double b) {
    return a > kNoDrop ? b / a : std::numeric_limits<double>::infinity();
  };
  c.ratio = m.mean_a > kNoDrop ? m.mean_b / m.mean_a : std::numeric_limits<double>::quiet_NaN();
  Rng rng(MetricSeed(config, m.metric));
  const auto boot = BootstrapMeans({&da, &db}, config.bootstrap_samples, rng);
  std::vector<double> boot_diff(boot[0].size()), boot_ratio(boot[0].size());
  for (size_t k = 0; k < boot_diff.size(); ++k) {
    boot_diff[k] = boot[1][k] - boot[0][k];
    boot_ratio[k] = ratio(boot[0][k], boot[1][k]);
  }
  m.ci_low = Percentile(boot_diff, 0.025);
  m.ci_high = Percentile(boot_diff, 0.975);
  m.p_value = SignFlipP(d, config.permutation_samples, rng);
  c.drop_a_ci_low = Percentile(boot[0], 0.025);
  c.drop_a_ci_high = Percentile(boot[0], 0.975);
  c.drop_b_ci_low = Percentile(boot[1], 0.025);
  c.drop_b_ci_high = Percentile(boot[1], 0.975);
  c.ratio_ci_low = Percentile(boot_ratio, 0.025);
  c.ratio_ci_high = Percentile(boot_ratio, 0.975);
  c.sources_a = SourcesOf(ids, metric, static_a, dynamic_a);
  c.sources_b = SourcesOf(ids, metric, static_b, dynamic_b);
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
  auto pts = [](double v) { return TableCell(100 * v, 1); };
  s << "| points | " << m.n << " | " << pts(m.mean_a) << " [" << pts(d.drop_a_ci_low) << ", "
    << pts(d.drop_a_ci_high) << "] | " << pts(m.mean_b) << " [" << pts(d.drop_b_ci_low) << ", "
    << pts(d.drop_b_ci_high) << "] | " << SignedCell(100 * m.diff, 1) << " | ["
    << SignedCell(100 * m.ci_low, 1) << ", " << SignedCell(100 * m.ci_high, 1) << "] | "
    << TableCell(m.p_value, 4) << " | " << TableCell(d.ratio, 2) << " | ["
    << TableCell(d.ratio_ci_low, 2) << ", " << TableCell(d.ratio_ci_high, 2) << "] |\n"
    << "\nDrop = static - dynamic per episode (dynamic runs averaged), in percentage points; "
       "paired bootstrap CIs over episodes; p from a sign-flip permutation test on the "
       "per-episode drop differences; a ratio or ratio bound of \"-\" is unbounded (A's drop "
       "was <= 0, or was in at least 2.5 % of the resamples).\n";
  if (d.sources_a.recorded > 0 || d.sources_b.recorded > 0)
    s << "\n" << SourcesTable(d, name_a, name_b);
  return s.str();
}

nlohmann::json DropJson(const DropComparison& d) {
  const MetricComparison& m = d.drops;
  return {{"metric", d.metric},
          {"n", m.n},
          {"dynamic_runs_a", d.dynamic_runs_a},
          {"dynamic_runs_b", d.dynamic_runs_b},
          {"drop_a", FiniteOrNull(m.mean_a)},
          {"drop_a_ci95", {FiniteOrNull(d.drop_a_ci_low), FiniteOrNull(d.drop_a_ci_high)}},
          {"drop_b", FiniteOrNull(m.mean_b)},
          {"drop_b_ci95", {FiniteOrNull(d.drop_b_ci_low), FiniteOrNull(d.drop_b_ci_high)}},
          {"diff", FiniteOrNull(m.diff)},
          {"diff_ci95", {FiniteOrNull(m.ci_low), FiniteOrNull(m.ci_high)}},
          {"p_value", FiniteOrNull(m.p_value)},
          {"ratio", FiniteOrNull(d.ratio)},
          {"ratio_ci95", {FiniteOrNull(d.ratio_ci_low), FiniteOrNull(d.ratio_ci_high)}},
          {"ratio_ci95_unbounded", std::isinf(d.ratio_ci_high)},
          {"sources_a", SourcesJson(d.sources_a)},
          {"sources_b", SourcesJson(d.sources_b)},
          {"blocking_route_increase_m", kBlockingRouteIncreaseM}};
}

std::string ComparisonTable(const std::vector<MetricComparison>& rows, const std::string& name_a,
                            const std::string& name_b) {
  std::ostringstream s;
  s << "| metric | n | " << name_a << " | " << name_b << " | diff (B-A) | 95% CI | p |\n"
    << "|---|---|---|---|---|---|---|\n";
  for (const MetricComparison& c : rows) {
    // Rates in percent (their differences in points), other metrics in their own unit.
    const bool rate = IsRateMetric(c.metric);
    const double k = rate ? 100.0 : 1.0;
    const int digits = rate ? 2 : 4;
    s << "| " << c.metric << (rate ? " (%)" : "") << " | " << c.n << " | "
      << TableCell(k * c.mean_a, digits) << " | " << TableCell(k * c.mean_b, digits) << " | "
      << SignedCell(k * c.diff, digits) << " | [" << SignedCell(k * c.ci_low, digits) << ", "
      << SignedCell(k * c.ci_high, digits) << "] | " << TableCell(c.p_value, 4)
      << (c.p_value < 0.05 ? " *" : "") << " |\n";
  }
  s << "\nRates (%) in percent, their differences in percentage points; paired bootstrap "
       "(percentile) CI; p from a two-sided sign-flip permutation test; * = p < 0.05; "
       "\"-\" = undefined.\n";
  return s.str();
}

nlohmann::json ComparisonJson(const std::vector<MetricComparison>& rows) {
  nlohmann::json j = nlohmann::json::object();
  for (const MetricComparison& c : rows) {
    j[c.metric] = {{"n", c.n},
                   {"mean_a", FiniteOrNull(c.mean_a)},
                   {"mean_b", FiniteOrNull(c.mean_b)},
                   {"diff", FiniteOrNull(c.diff)},
                   {"ci95", {FiniteOrNull(c.ci_low), FiniteOrNull(c.ci_high)}},
                   {"p_value", FiniteOrNull(c.p_value)}};
  }
  return j;
}

}  // namespace safevln
