// What `--planner auto` and `--waypoints auto` of the ETPNav agent resolve to. A model the user
// named must load (a missing or incomplete one is an error naming the directory and the file);
// only when no model was named may `auto` fall back, and the fallback is announced on stderr and
// recorded in the run's metadata, because the teacher planner is privileged (it reads the goal)
// and its numbers must never pass for the learned agent's.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "safevln/data/vocab.h"

namespace safevln::cli {

struct EtpNavArgs;

struct ResolvedAgentChoice {
  std::string planner;                  // learned | teacher ("" for the baseline agents)
  std::string planner_fallback_reason;  // why `auto` chose the teacher; "" when it did not
  std::string waypoints;                // learned | geometric
  std::string waypoints_fallback_reason;
  // Learned planner: its directory, the vocab size of each planner (the ensemble's members
  // after the first) and, when the directory records it (vocab.json), the training vocabulary
  // itself, which the episodes' instruction_vocab must match.
  std::string planner_dir;
  std::vector<int> planner_vocab_sizes;
  std::optional<Vocab> planner_vocab;
  // {planner_resolved, waypoints_resolved[, *_fallback_reason]}; {} for baseline agents.
  nlohmann::json ToJson() const;
};

// Where a learned agent's models live: the default directory, the files it must hold and the
// command that trains them.
struct AgentModelLayout {
  std::string default_dir;
  std::vector<std::string> files;
  std::string train_command;
};
AgentModelLayout EtpNavModelLayout();  // models/agent
// models/<agent> of a candidate agent (cwp, gridmm).
AgentModelLayout CandidateModelLayout(const std::string& agent);
// The layout of `agent` (etpnav, cwp or gridmm).
AgentModelLayout ModelLayoutOf(const std::string& agent);

// The first of the layout's files that `dir` lacks; "" when all are there.
std::string MissingAgentModelFile(const std::string& dir, const AgentModelLayout& layout);

// "learned" or "teacher" for --planner/--agent-model (the directory defaults to
// layout.default_dir). Throws InputError for an unknown --planner, for --agent-model with
// --planner teacher, and naming the missing file when --planner learned or a named
// --agent-model lacks a model file.
void ResolvePlanner(const EtpNavArgs& e, const AgentModelLayout& layout, ResolvedAgentChoice* out);
// "learned" or "geometric" for --waypoints/--waypoint-model. Throws InputError for
// --waypoint-model with --waypoints geometric; a named model that is missing is reported by the
// loader.
void ResolveWaypoints(const EtpNavArgs& e, ResolvedAgentChoice* out);
// Throws InputError(episodes_path, "instruction_vocab") when `c` is a learned planner that was
// trained on another vocabulary than the episodes' (compared word by word when the model
// directory records its vocab, else by size): the file's token ids would name other words.
// Returns how it checked ("words", or "size only: <why>", announced on stderr), "" when `c` has
// no learned planner.
std::string CheckVocabFitsPlanner(const ResolvedAgentChoice& c, const Vocab& episodes_vocab,
                                  const std::string& episodes_path);
// One stderr line per fallback of `c`.
void AnnounceFallbacks(const ResolvedAgentChoice& c);

}  // namespace safevln::cli
