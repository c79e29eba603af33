#include "safevln/core/rank_group.h"

#include <algorithm>

#include "safevln/core/check.h"

namespace safevln {
namespace {

class OneProcessGroup final : public RankGroup {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  void SumInPlace(std::vector<float>*) const override {}
  void SumInPlace(std::vector<double>*) const override {}
  std::vector<std::string> AllGather(const std::string& payload) const override {
    return {payload};
  }
};

}  // namespace

const RankGroup& OneProcess() {
  static const OneProcessGroup group;
  return group;
}

std::pair<size_t, size_t> RankShare(size_t n, int rank, int size) {
  SAFEVLN_CHECK(size >= 1 && rank >= 0 && rank < size);
  const size_t s = static_cast<size_t>(size), r = static_cast<size_t>(rank);
  const size_t base = n / s, extra = n % s;
  const size_t begin = r * base + std::min(r, extra);
  return {begin, begin + base + (r < extra ? 1 : 0)};
}

}  // namespace safevln
