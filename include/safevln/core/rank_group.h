// The processes that share one data-parallel computation: a single process, or the ranks of
// an MPI job (cluster/cluster.h implements this interface, so modules that split their work
// among ranks never see MPI). Every call is collective: each rank of the group makes the same
// calls in the same order.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace safevln {

class RankGroup {
 public:
  virtual ~RankGroup() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  bool is_root() const { return rank() == 0; }
  bool distributed() const { return size() > 1; }

  // Element-wise sum over the ranks, in place. Every rank receives the same bits (the sum is
  // formed once, on rank 0, and sent to all), so replicas that apply it stay identical.
  virtual void SumInPlace(std::vector<float>* values) const = 0;
  virtual void SumInPlace(std::vector<double>* values) const = 0;
  // Every rank's `payload`, in rank order, on every rank.
  virtual std::vector<std::string> AllGather(const std::string& payload) const = 0;
};

// The group of one process: sums and gathers return their input.
const RankGroup& OneProcess();

// Rank `rank`'s contiguous share [begin, end) of `n` items split among `size` ranks: the first
// n % size ranks take one item more. Shares are empty when n < size.
std::pair<size_t, size_t> RankShare(size_t n, int rank, int size);

}  // namespace safevln
