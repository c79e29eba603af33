// Paired comparison of two runs on the same episodes: per metric the mean difference (B - A),
// a percentile bootstrap 95 % confidence interval and a paired sign-flip permutation test.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace safevln {

struct CompareConfig {
  int bootstrap_samples = 10000;
  int permutation_samples = 10000;
  uint64_t seed = 0;
};

struct MetricComparison {
  std::string metric;
  size_t n = 0;          // paired episodes
  double mean_a = 0, mean_b = 0;
  double diff = 0;       // mean of (b - a)
  double ci_low = 0, ci_high = 0;
  double p_value = 1;    // two-sided, sign-flip permutation test on the paired differences
};

// Paired values -> comparison. Deterministic for a seed.
MetricComparison ComparePaired(const std::string& metric, const std::vector<double>& a,
                               const std::vector<double>& b, const CompareConfig& config);

// Compares two results.json documents (keyed by episode id) on every numeric field present
// in both; episodes missing from either are skipped (their count is in the JSON summary).
// Throws InputError when no episode ids are shared.
std::vector<MetricComparison> CompareResults(const nlohmann::json& a, const nlohmann::json& b,
                                             const CompareConfig& config,
                                             const std::string& name_a = "A",
                                             const std::string& name_b = "B");

std::string ComparisonTable(const std::vector<MetricComparison>& rows, const std::string& name_a,
                            const std::string& name_b);
nlohmann::json ComparisonJson(const std::vector<MetricComparison>& rows);

}  // namespace safevln
