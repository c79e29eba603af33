// Imitation learning of the planner on stored samples: Safe-VLN's loss
// L = -(lambda1 log p(best) + lambda2 log p(second)) with p the softmax over the selectable
// nodes (lambda2 = 0 is the paper's "without re-selection loss" row), AdamW, shuffled
// mini-batches, gradient clipping. Deterministic for a seed and a thread count.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "safevln/core/rank_group.h"
#include "safevln/nn/planner_model.h"
#include "safevln/nn/planner_sample.h"

namespace safevln {

struct PlannerLossConfig {
  float lambda1 = 0.8f;
  float lambda2 = 0.2f;
  void Validate() const;  // throws ConfigError
};

struct PlannerOptimConfig {
  PlannerLossConfig loss;
  int batch_size = 32;
  float lr = 5e-4f;
  float weight_decay = 1e-4f;
  float grad_clip = 2.0f;  // global norm; <= 0 disables
  // Data-parallel ranks (rank_group.h; nullptr = this process alone): each rank takes a share
  // of every batch and the gradients are summed over the ranks before clipping. Every rank
  // must hold the same samples.
  const RankGroup* ranks = nullptr;
  void Validate() const;  // throws ConfigError
};

// The loss of one sample for given logits (the formula; for tests and reports). Terms whose
// label is -1 or not selectable are dropped.
double PlannerLoss(const std::vector<float>& logits, const PlannerSample& sample,
                   const PlannerLossConfig& config);

struct PlannerEpochStats {
  double loss = 0;      // mean per sample
  double accuracy = 0;  // argmax == best
  int samples = 0;
  double seconds = 0;  // wall time of the epoch
};

class PlannerTrainer {
 public:
  // Trains `model` in place (the model must outlive the trainer).
  PlannerTrainer(PlannerModel* model, const PlannerOptimConfig& config);
  ~PlannerTrainer();

  // One pass over the labelled samples (best >= 0) in an order drawn from `seed`.
  PlannerEpochStats TrainEpoch(const std::vector<PlannerSample>& samples, uint64_t seed,
                               bool progress = false);
  // Loss/accuracy without updates.
  PlannerEpochStats Evaluate(const std::vector<PlannerSample>& samples) const;

  void SaveState(const std::string& path) const;  // optimiser state, atomically
  void LoadState(const std::string& path);        // throws InputError

  struct Impl;  // the optimiser (src/nn, torch)

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace safevln
