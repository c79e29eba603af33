// Data-parallel training steps (core/rank_group.h): each rank takes a share of every batch,
// weights its loss so that the sum over the ranks is the whole batch's loss, and the ranks sum
// their gradients before the optimiser step. The result is the step one process would take on
// the whole batch, up to float rounding in the sums; for one process every weight is exactly 1
// and nothing is summed, so single-process training is unchanged bit for bit.
#pragma once

#include <torch/torch.h>

#include <vector>

#include "safevln/core/rank_group.h"

namespace safevln::nn_internal {

// A loss term as this rank computed it: the mean over `count` local units (samples, or cells
// for a masked mean; the term was divided by max(1, count)). `mean` is undefined on a rank
// whose share of the batch is empty.
struct LossTerm {
  torch::Tensor mean;
  double count = 0;
};

// Sum over the terms of mean * max(1, count) / max(1, count summed over the ranks): this
// rank's part of the whole batch's loss. Collective (one sum of the counts). Undefined when
// every local term is.
torch::Tensor BatchLossShare(const std::vector<LossTerm>& terms, const RankGroup& ranks);

// Sums the gradients of `params` over the ranks, in place. A parameter without a gradient on
// every rank keeps none (the optimiser then skips it, as it would in one process). Collective.
void SumGradients(const std::vector<torch::Tensor>& params, const RankGroup& ranks);

// `values` summed over the ranks. Collective.
std::vector<double> SumOverRanks(std::vector<double> values, const RankGroup& ranks);

}  // namespace safevln::nn_internal
