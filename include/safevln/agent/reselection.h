// Safe-VLN's re-selection navigator: when the agent collides on the way to the chosen waypoint
// and stops making progress, the waypoint is marked blocked (masked in this and every later
// planning step) and the next best ghost of the planner's scores is chosen instead of
// retrying the same one.
//
// "Stops making progress" is the safety module's StallDetector (safety/stall_detector.h), over
// the controller's forward steps of the current leg (tryout probes excluded); the next ghost
// is the safety module's NextBestCandidate over the same step's scores.
//
// What a stall blocks, and what undoes it (the rules that keep re-selection from costing SR;
// docs/agent.md has the measurements):
//   1. block_pairs: the (ghost, front node) pair the stalled route used, not the ghost. The
//      ghost stays selectable through its other fronts; blocked when all fronts are.
//   2. TopoGraphConfig::unblock_on_new_front: a later candidate merging into the ghost from a
//      visited node that is not a blocked front reopens it (seen from a new place, the
//      stalled leg says nothing about the new one).
//   3. fallback_to_blocked: when only STOP is left selectable, the per-front blocks are
//      dropped and the step is scored again (a dynamic-obstacle block stays).
//   4. return_after_stall_m: the route to the re-selected ghost first walks back to the node
//      where the agent decided, so the new leg does not start beside the obstacle.
//   5. detour_beyond_m (off by default): a stall on the last leg (toward the ghost) first
//      tries to get past what blocks it, with the JPS local planner on the egocentric depth
//      grid, to the point that far beyond the ghost on the line from the agent, when the grid
//      shows a free path to that point (behind a wall it does not); arriving
//      there ends the travel as if the ghost was reached. Only when that fails do rules 1-4
//      act. A person standing on the ghost is the case it is for.
//
// ReselectTrigger::kTrapped is the authors' released rule (references.md section 12) instead of
// rules 1-5: re-select only when the controller's Tryout found no direction that moves
// (controller.h), consume (delete) the ghost it tried, as ETPNav deletes every ghost it
// travels to, so that a later sighting adds it again, and go to the next best ghost not yet
// tried in this planning step.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "safevln/agent/planner.h"
#include "safevln/safety/stall_detector.h"

namespace safevln {

inline constexpr float kMaxDetourBeyondM = 3.0f;  // a detour point stays on the 6 m JPS grid

// What makes the agent give up the chosen ghost: a stall (StallDetector over the leg's
// forward steps; rules 1-5) or a Tryout in which no probe moved (the released code).
enum class ReselectTrigger { kStall, kTrapped };
const char* ReselectTriggerName(ReselectTrigger t);  // "stall", "trapped"
std::optional<ReselectTrigger> ParseReselectTrigger(const std::string& name);

struct ReselectionConfig {
  ReselectTrigger trigger = ReselectTrigger::kStall;
  StallConfig stall;
  int max_per_planning_step = 3;  // re-selections before giving up the planning step
  // Rule 1: a stall blocks the (ghost, front node) pair the leg started from, not the ghost
  // (TopoGraph::BlockGhostFrom); rule 2 (TopoGraphConfig::unblock_on_new_front) lets a later
  // sighting from another visited node reopen it. Off: the ghost is blocked for every route.
  bool block_pairs = true;
  // Rule 3: when every ghost is blocked and only STOP is left, drop the per-front blocks and
  // score again rather than stopping far from the goal (TopoGraph::ClearFrontBlocks).
  bool fallback_to_blocked = true;
  // Rule 4: after a stall the agent stands beside an obstacle, away from the node where it
  // decided; the route to the re-selected ghost first walks back to that node when the agent
  // is more than this far (m) from it, so the next leg starts where the graph edge does
  // (0 = go straight from the stall position).
  float return_after_stall_m = 0.5f;
  // Rule 5: > 0 turns the detour on (then >= detour_radius_m, so that a detour is never
  // done before it starts). It ends within detour_radius_m of its point, or fails after
  // about detour_max_actions actions (turns included; checked between replanned pieces) or
  // a stall of its own.
  float detour_beyond_m = 0.0f;
  float detour_radius_m = 0.5f;  // as TopoGraphConfig's 0.5 m localisation radius
  int detour_max_actions = 40;
  void Validate() const;  // throws ConfigError
};

// The best selectable ghost by `logits` whose graph id is not in `excluded` (the graph's
// blocked flags are already part of `selectable`); -1 when none is left.
int NextBestGhost(const std::vector<float>& logits, const PlannerInput& input,
                  const std::vector<int>& excluded_graph_ids);

}  // namespace safevln
