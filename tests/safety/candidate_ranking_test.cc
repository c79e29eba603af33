#include "safevln/safety/candidate_ranking.h"

#include <gtest/gtest.h>

namespace safevln {
namespace {

TEST(CandidateRanking, DescendingScoreTiesToTheLowerIndexIneligibleLeftOut) {
  const std::vector<float> scores = {0.2f, 0.9f, 0.5f, 0.9f, 3.0f};
  const std::vector<bool> eligible = {true, true, true, true, false};
  EXPECT_EQ(RankCandidates(scores, eligible), (std::vector<int>{1, 3, 2, 0}));
}

TEST(CandidateRanking, NextBestSkipsTriedAndEndsWithMinusOne) {
  const std::vector<float> scores = {0.2f, 0.9f, 0.5f};
  const std::vector<bool> all(3, true);
  EXPECT_EQ(NextBestCandidate(scores, all, {}), 1);
  EXPECT_EQ(NextBestCandidate(scores, all, {1}), 2);
  EXPECT_EQ(NextBestCandidate(scores, all, {1, 2}), 0);
  EXPECT_EQ(NextBestCandidate(scores, all, {0, 1, 2}), -1);
  EXPECT_EQ(NextBestCandidate(scores, {true, false, false}, {0}), -1);
  EXPECT_EQ(NextBestCandidate({}, {}, {}), -1);
}

}  // namespace
}  // namespace safevln
