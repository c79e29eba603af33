#include <optional>

#include "safevln/agent/navigation_agent.h"
#include "safevln/core/rng.h"
#include "safevln/sim/greedy_follower.h"

namespace safevln {
namespace {

// Privileged: follows the geodesic to the episode's goal and stops within 0.5 m.
class OracleAgent : public NavigationAgent {
 public:
  void Reset(Simulator& sim, const EpisodeContext& ctx) override {
    follower_.emplace(sim, ctx.episode->goals.front().position);
  }
  Action Act(Simulator& sim) override { return follower_->NextAction(sim.state()); }

 private:
  std::optional<GreedyGeodesicFollower> follower_;
};

class RandomAgent : public NavigationAgent {
 public:
  explicit RandomAgent(const BaselineAgentConfig& c) : config_(c) {}
  void Reset(Simulator&, const EpisodeContext& ctx) override { rng_ = Rng(ctx.seed); }
  Action Act(Simulator&) override {
    const double u = rng_.Uniform();
    if (u < config_.random_stop_prob) return Action::kStop;
    if (u < config_.random_stop_prob + config_.random_forward_prob) return Action::kMoveForward;
    return rng_.Bernoulli(0.5) ? Action::kTurnLeft : Action::kTurnRight;
  }

 private:
  BaselineAgentConfig config_;
  Rng rng_;
};

class ForwardAgent : public NavigationAgent {
 public:
  explicit ForwardAgent(const BaselineAgentConfig& c) : config_(c) {}
  void Reset(Simulator&, const EpisodeContext&) override { steps_ = 0; }
  Action Act(Simulator&) override {
    return steps_++ < config_.forward_steps ? Action::kMoveForward : Action::kStop;
  }

 private:
  BaselineAgentConfig config_;
  int steps_ = 0;
};

}  // namespace

std::unique_ptr<NavigationAgent> MakeBaselineAgent(const std::string& name,
                                                   const BaselineAgentConfig& config) {
  if (name == "oracle") return std::make_unique<OracleAgent>();
  if (name == "random") return std::make_unique<RandomAgent>(config);
  if (name == "forward") return std::make_unique<ForwardAgent>(config);
  return nullptr;
}

}  // namespace safevln
