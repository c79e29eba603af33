// Ranking candidates by the planner's scores: the choice of a planning step, and the
// re-selection navigator's "next best candidate of the same scores, never a failed one again".
#pragma once

#include <vector>

namespace safevln {

// Indices of the eligible candidates by descending score (ties: lower index first).
// `eligible` has one flag per score.
std::vector<int> RankCandidates(const std::vector<float>& scores,
                                const std::vector<bool>& eligible);

// The best eligible candidate whose index is not in `tried`; -1 when none is left.
int NextBestCandidate(const std::vector<float>& scores, const std::vector<bool>& eligible,
                      const std::vector<int>& tried);

}  // namespace safevln
