#include "safevln/agent/reselection.h"

#include <algorithm>

#include "safevln/core/error.h"
#include "safevln/safety/candidate_ranking.h"

namespace safevln {

const char* ReselectTriggerName(ReselectTrigger t) {
  return t == ReselectTrigger::kTrapped ? "trapped" : "stall";
}

std::optional<ReselectTrigger> ParseReselectTrigger(const std::string& name) {
  for (ReselectTrigger t : {ReselectTrigger::kStall, ReselectTrigger::kTrapped}) {
    if (name == ReselectTriggerName(t)) return t;
  }
  return std::nullopt;
}

void ReselectionConfig::Validate() const {
  stall.Validate();
  if (!(return_after_stall_m >= 0.0f)) {
    throw ConfigError("reselection.return_after_stall_m", "must be >= 0");
  }
  if (!(detour_beyond_m >= 0.0f && detour_beyond_m <= kMaxDetourBeyondM)) {
    throw ConfigError("reselection.detour_beyond_m", "must be in [0, 3]");
  }
  if (detour_beyond_m > 0.0f && detour_beyond_m < detour_radius_m) {
    throw ConfigError("reselection.detour_beyond_m", "must be 0 or >= detour_radius_m");
  }
  if (!(detour_radius_m > 0.0f)) throw ConfigError("reselection.detour_radius_m", "must be > 0");
  if (detour_max_actions < 1) throw ConfigError("reselection.detour_max_actions", "must be >= 1");
  if (max_per_planning_step < 0) {
    throw ConfigError("reselection.max_per_planning_step", "must be >= 0");
  }
}

int NextBestGhost(const std::vector<float>& logits, const PlannerInput& input,
                  const std::vector<int>& excluded_graph_ids) {
  std::vector<bool> eligible(input.nodes.size(), false);
  for (size_t i = 0; i < input.nodes.size(); ++i) {
    const PlannerNode& n = input.nodes[i];
    if (!n.selectable || n.kind != PlannerNodeKind::kGhost) continue;
    const GraphNode& g = input.graph->node(n.graph_id);
    eligible[i] = !g.blocked && !g.removed &&
                  std::find(excluded_graph_ids.begin(), excluded_graph_ids.end(), n.graph_id) ==
                      excluded_graph_ids.end();
  }
  return NextBestCandidate(logits, eligible, {});
}

}  // namespace safevln
