#include "data_parallel.h"

#include <algorithm>
#include <cstring>

namespace safevln::nn_internal {

torch::Tensor BatchLossShare(const std::vector<LossTerm>& terms, const RankGroup& ranks) {
  torch::Tensor total;
  auto add = [&total](const torch::Tensor& t) { total = total.defined() ? total + t : t; };
  if (!ranks.distributed()) {
    for (const LossTerm& t : terms) {
      if (t.mean.defined()) add(t.mean);
    }
    return total;
  }
  std::vector<double> counts;
  for (const LossTerm& t : terms) counts.push_back(t.mean.defined() ? t.count : 0.0);
  const std::vector<double> global = SumOverRanks(counts, ranks);
  for (size_t i = 0; i < terms.size(); ++i) {
    if (!terms[i].mean.defined()) continue;
    add(terms[i].mean * (std::max(1.0, counts[i]) / std::max(1.0, global[i])));
  }
  return total;
}

void SumGradients(const std::vector<torch::Tensor>& params, const RankGroup& ranks) {
  if (!ranks.distributed()) return;
  // One buffer: every parameter's gradient (zeros where it has none), then one 0/1 flag per
  // parameter that says whether this rank had one.
  size_t n = 0;
  for (const auto& p : params) n += static_cast<size_t>(p.numel());
  std::vector<float> buf(n + params.size(), 0.0f);
  size_t at = 0;
  for (size_t i = 0; i < params.size(); ++i) {
    const torch::Tensor& g = params[i].grad();
    const size_t len = static_cast<size_t>(params[i].numel());
    if (g.defined()) {
      const torch::Tensor c = g.to(torch::kFloat32).contiguous();
      std::memcpy(buf.data() + at, c.data_ptr<float>(), len * sizeof(float));
      buf[n + i] = 1.0f;
    }
    at += len;
  }
  ranks.SumInPlace(&buf);
  at = 0;
  for (size_t i = 0; i < params.size(); ++i) {
    torch::Tensor p = params[i];
    const size_t len = static_cast<size_t>(p.numel());
    if (buf[n + i] > 0.0f) {
      torch::Tensor sum = torch::from_blob(buf.data() + at, p.sizes(), torch::kFloat32).clone();
      p.mutable_grad() = sum.to(p.dtype());
    }
    at += len;
  }
}

std::vector<double> SumOverRanks(std::vector<double> values, const RankGroup& ranks) {
  ranks.SumInPlace(&values);
  return values;
}

}  // namespace safevln::nn_internal
