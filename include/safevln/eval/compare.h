// Paired comparison of two runs on the same episodes: per metric the mean difference (B - A),
// a percentile bootstrap 95 % confidence interval and a paired sign-flip permutation test.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace safevln {

// Fewer resamples give CIs and p-values too coarse to report (p >= 1 / (samples + 1)).
constexpr int kMinResamples = 1000;

struct CompareConfig {
  int bootstrap_samples = 10000;    // >= kMinResamples
  int permutation_samples = 10000;  // >= kMinResamples
  uint64_t seed = 0;
  // Compare the episodes the runs share instead of refusing runs on different episode sets.
  bool common_subset = false;
  void Validate() const;  // throws ConfigError
};

struct MetricComparison {
  std::string metric;
  size_t n = 0;  // paired episodes
  double mean_a = 0, mean_b = 0;
  double diff = 0;  // mean of (b - a)
  double ci_low = 0, ci_high = 0;
  double p_value = 1;  // two-sided, sign-flip permutation test on the paired differences
};

// The q-quantile of v (q in [0, 1], v not empty): linear interpolation between order
// statistics; an infinite neighbour makes the result infinite (no inf - inf).
double Percentile(std::vector<double> v, double q);

// Paired values -> comparison. Deterministic for a seed.
MetricComparison ComparePaired(const std::string& metric, const std::vector<double>& a,
                               const std::vector<double>& b, const CompareConfig& config);

// A results.json document and the name errors give for it (its path, or a run name).
struct NamedResults {
  std::string name;
  nlohmann::json results;
};

// Throws InputError naming the document unless it is a non-empty per-episode results.json: an
// object of objects keyed by integer episode ids (an aggregate metrics.json is refused).
void CheckPerEpisodeResults(const NamedResults& doc);

struct EpisodeOverlap {
  size_t in_a = 0, in_b = 0, shared = 0;
};
EpisodeOverlap CountOverlap(const nlohmann::json& a, const nlohmann::json& b);

// The episode ids every document holds (in the first one's order), after CheckPerEpisodeResults
// on each. Throws InputError naming the document when it shares no id with the first, when an
// episode's scene_id or instruction_text (where both records have one) differs from the first
// document's, and, unless `common_subset`, when its episode ids are not exactly the first's
// (the message gives the counts and one episode that is not shared).
std::vector<std::string> PairedEpisodeIds(const std::vector<const NamedResults*>& docs,
                                          bool common_subset);

// Compares two results.json documents on the episodes of PairedEpisodeIds (config.common_subset)
// and every field that is numeric in some episode of each. A field numeric in some episode of
// either must be, in every episode of both, a number, null (NaN as written; that episode is
// left out of the metric) or absent (likewise); anything else throws InputError naming the
// document, the episode and the field.
std::vector<MetricComparison> CompareResults(const NamedResults& a, const NamedResults& b,
                                             const CompareConfig& config);

// `field` paired over the episodes of PairedEpisodeIds of all documents, where each side's
// value of an episode is its mean over that side's runs (e.g. a static run and its runs with
// dynamic obstacles). Throws ConfigError when a side has no run; InputError as
// PairedEpisodeIds does.
MetricComparison ComparePairedMeans(const std::string& field, const std::vector<NamedResults>& a,
                                    const std::vector<NamedResults>& b,
                                    const CompareConfig& config);

// Where one agent's drop comes from, counted over its episode runs with obstacles (one per
// episode and dynamic run). An event "blocks" when it lengthened the agent's shortest route to
// the goal by more than kBlockingRouteIncreaseM or cut it off (the per-episode
// dynamic_route_increase_m of physical runs). Lost: the metric is lower than without
// obstacles; gained: higher.
constexpr double kBlockingRouteIncreaseM = 0.5;
struct DropSources {
  size_t runs = 0;
  size_t recorded = 0;  // runs whose results carry route records
  size_t blocking = 0;  // runs with a blocking event
  size_t lost_blocking = 0, lost_other = 0, gained = 0;
};

// How much a metric (default SR) drops when dynamic obstacles are added, for two agents A and B
// on the same episodes, and whether B's drop is smaller. Per episode e the drop is
// static(e) - mean over the dynamic runs of dynamic(e); several dynamic runs (seeds) of one
// agent are averaged per episode, so the episode stays the resampling unit.
struct DropComparison {
  std::string metric;
  size_t dynamic_runs_a = 0, dynamic_runs_b = 0;
  // mean_a / mean_b = the drops of A and B, diff = drop B - drop A, with its paired CI and p.
  MetricComparison drops;
  double drop_a_ci_low = 0, drop_a_ci_high = 0;
  double drop_b_ci_low = 0, drop_b_ci_high = 0;
  // drop B / drop A and its percentile bootstrap CI. Resamples where A's drop is <= 0 count as
  // +infinity (the ratio has no meaning there; +inf is the conservative side for "B drops
  // less"), so an unbounded bound is +inf. NaN when A's observed drop is <= 0. In DropJson
  // both become null; "ratio_ci95_unbounded" tells an unbounded upper bound apart.
  double ratio = 0, ratio_ci_low = 0, ratio_ci_high = 0;
  DropSources sources_a, sources_b;
};

// `metric` is a fraction where higher is better (success, oracle_success, spl, ndtw, sdtw;
// else ConfigError). Episodes are PairedEpisodeIds of all documents (static A first). Throws
// InputError naming the document when a dynamic list is empty, when PairedEpisodeIds does, or
// when a paired episode lacks the metric.
DropComparison CompareDrops(const std::string& metric, const NamedResults& static_a,
                            const std::vector<NamedResults>& dynamic_a,
                            const NamedResults& static_b,
                            const std::vector<NamedResults>& dynamic_b,
                            const CompareConfig& config);
std::string DropTable(const DropComparison& d, const std::string& name_a,
                      const std::string& name_b);
nlohmann::json DropJson(const DropComparison& d);

std::string ComparisonTable(const std::vector<MetricComparison>& rows, const std::string& name_a,
                            const std::string& name_b);
nlohmann::json ComparisonJson(const std::vector<MetricComparison>& rows);

}  // namespace safevln
