#include "safevln/core/point_index.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "safevln/core/rng.h"

namespace safevln {
namespace {

TEST(PointIndex2D, MatchesBruteForceWithinTheCellAndIsInfiniteBeyond) {
  Rng rng(7);
  std::vector<Vec2f> points;
  for (int i = 0; i < 2000; ++i) {
    points.emplace_back(rng.Uniform(-20.0f, 20.0f), rng.Uniform(-20.0f, 20.0f));
  }
  const float cell = 0.5f;
  const PointIndex2D index(points, cell);
  int within = 0;
  for (int q = 0; q < 3000; ++q) {
    const Vec2f p(rng.Uniform(-21.0f, 21.0f), rng.Uniform(-21.0f, 21.0f));
    float brute = std::numeric_limits<float>::infinity();
    for (const Vec2f& x : points) brute = std::min(brute, (x - p).norm());
    const float got = index.NearestWithinCell(p);
    if (brute <= cell) {
      ++within;
      ASSERT_FLOAT_EQ(got, brute);
    } else {
      ASSERT_TRUE(std::isinf(got)) << brute;
    }
  }
  EXPECT_GT(within, 300);  // both branches are exercised
  EXPECT_LT(within, 2900);
}

}  // namespace
}  // namespace safevln
