// RankShare splits n items into contiguous, ordered shares that cover them exactly once and
// differ in size by at most one; the one-process group returns its input.
#include "safevln/core/rank_group.h"

#include <gtest/gtest.h>

namespace safevln {
namespace {

TEST(RankShare, CoversEveryItemOnceInOrderAndBalanced) {
  for (size_t n : {0u, 1u, 2u, 5u, 13u, 64u}) {
    for (int size : {1, 2, 3, 8}) {
      size_t next = 0, smallest = n, largest = 0;
      for (int r = 0; r < size; ++r) {
        const auto [begin, end] = RankShare(n, r, size);
        EXPECT_EQ(begin, next) << n << " " << size << " " << r;
        ASSERT_LE(begin, end);
        smallest = std::min(smallest, end - begin);
        largest = std::max(largest, end - begin);
        next = end;
      }
      EXPECT_EQ(next, n);
      EXPECT_LE(largest - smallest, 1u);
    }
  }
  EXPECT_EQ(RankShare(13, 0, 2), std::make_pair(size_t{0}, size_t{7}));
  EXPECT_EQ(RankShare(13, 1, 2), std::make_pair(size_t{7}, size_t{13}));
  EXPECT_EQ(RankShare(1, 1, 2), std::make_pair(size_t{1}, size_t{1}));  // empty share
}

TEST(OneProcess, SumsAndGathersAreTheIdentity) {
  const RankGroup& g = OneProcess();
  EXPECT_EQ(g.rank(), 0);
  EXPECT_EQ(g.size(), 1);
  EXPECT_FALSE(g.distributed());
  std::vector<double> d = {1.5, -2.0};
  g.SumInPlace(&d);
  EXPECT_EQ(d, (std::vector<double>{1.5, -2.0}));
  EXPECT_EQ(g.AllGather("abc"), std::vector<std::string>{"abc"});
}

}  // namespace
}  // namespace safevln
