// The interface every navigator implements for the episode runner, and the non-learning
// agents used as sanity rows: the oracle (greedy geodesic follower), random and forward-only.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "safevln/data/episode.h"
#include "safevln/sim/simulator.h"

namespace safevln {

struct EpisodeContext {
  const Episode* episode = nullptr;
  uint64_t seed = 0;  // DeriveSeed(run seed, episode id)
};

class NavigationAgent {
 public:
  virtual ~NavigationAgent() = default;
  // Called after the simulator was reset to the episode's start pose.
  virtual void Reset(Simulator& sim, const EpisodeContext& context) = 0;
  // The next action; the runner applies it with sim.Step().
  virtual Action Act(Simulator& sim) = 0;
  // Agent-specific per-episode numbers (re-selections, planning time, ...), merged into the
  // episode's result record.
  virtual nlohmann::json EpisodeStats() const { return nlohmann::json::object(); }
  // What the agent did while choosing its last action, for the per-step trajectory record:
  // "" = nothing notable, else event names joined by '+' (etpnav: stall, reselection,
  // decision, dynamic_obstacle, tryout, in that order). Recording it changes no behaviour.
  virtual std::string LastActEvent() const { return ""; }
};

// LastActEvent()'s text: the names whose flag is set, joined by '+', in the given order.
inline std::string JoinActEvents(std::initializer_list<std::pair<bool, const char*>> events) {
  std::string out;
  for (const auto& [happened, name] : events) {
    if (!happened) continue;
    if (!out.empty()) out += "+";
    out += name;
  }
  return out;
}

struct BaselineAgentConfig {
  int forward_steps = 40;          // forward-only: steps before STOP (~R2R-CE train mean)
  double random_stop_prob = 0.02;  // random: per-step STOP probability
  double random_forward_prob = 0.68;
};

// "oracle", "random" or "forward"; nullptr for an unknown name.
std::unique_ptr<NavigationAgent> MakeBaselineAgent(const std::string& name,
                                                   const BaselineAgentConfig& config = {});

}  // namespace safevln
