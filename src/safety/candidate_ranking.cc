#include "safevln/safety/candidate_ranking.h"

#include <algorithm>

#include "safevln/core/check.h"

namespace safevln {

std::vector<int> RankCandidates(const std::vector<float>& scores,
                                const std::vector<bool>& eligible) {
  SAFEVLN_CHECK(scores.size() == eligible.size());
  std::vector<int> idx;
  for (size_t i = 0; i < scores.size(); ++i) {
    if (eligible[i]) idx.push_back(static_cast<int>(i));
  }
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return scores[a] > scores[b]; });
  return idx;
}

int NextBestCandidate(const std::vector<float>& scores, const std::vector<bool>& eligible,
                      const std::vector<int>& tried) {
  for (int i : RankCandidates(scores, eligible)) {
    if (std::find(tried.begin(), tried.end(), i) == tried.end()) return i;
  }
  return -1;
}

}  // namespace safevln
