// Deterministic random numbers. No global RNG: every stochastic component takes an Rng&.
// Implemented here (not std:: distributions) so results are identical across standard libraries.
#pragma once

#include <cstdint>

namespace safevln {

// xoshiro256** seeded through splitmix64.
class Rng {
 public:
  explicit Rng(uint64_t seed = 0);
  uint64_t NextU64();
  // Uniform in [0, 1).
  double Uniform();
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi);
  // Uniform integer in [0, n); n > 0.
  uint64_t UniformInt(uint64_t n);
  // Uniform integer in [lo, hi] (inclusive).
  int64_t UniformInt(int64_t lo, int64_t hi);
  // Standard normal (Box-Muller, no cached second value so the stream is position-independent).
  double Normal();
  bool Bernoulli(double p) { return Uniform() < p; }

 private:
  uint64_t s_[4];
};

// Seed of a sub-stream, e.g. DeriveSeed(base_seed, episode_id).
uint64_t DeriveSeed(uint64_t base, uint64_t id);

}  // namespace safevln
