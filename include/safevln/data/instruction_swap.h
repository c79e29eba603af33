// Language diagnostics: does an agent read its instruction, or follow the house's layout?
// `eval --instructions shuffled|blank` runs it with another path's instruction or with none.
#pragma once

#include <optional>
#include <string>

#include "safevln/data/episode.h"

namespace safevln {

enum class InstructionSource { kOriginal, kShuffled, kBlank };

// "original" | "shuffled" | "blank"; nullopt for anything else.
std::optional<InstructionSource> ParseInstructionSource(const std::string& text);
const char* InstructionSourceName(InstructionSource s);

struct InstructionSwapStats {
  int changed = 0;
  // Episodes left with their own instruction: shuffled, a scene whose episodes all follow one
  // path (no other path's instruction exists there).
  int unchanged = 0;
};

// Gives every episode another path's instruction from the same scene: within a scene the
// paths (trajectory_id) are ordered by id, and the k-th episode of a path takes the
// instruction of the (k mod n)-th episode of the next path (cyclically). Deterministic, no
// episode keeps an instruction of its own path, and every instruction stays in use.
InstructionSwapStats ShuffleInstructionsWithinScenes(EpisodeFile* file);
// Empty text and all-padding tokens (the planner then reads one unknown token).
InstructionSwapStats BlankInstructions(EpisodeFile* file);
// Applies `source` (a no-op for kOriginal).
InstructionSwapStats ApplyInstructionSource(InstructionSource source, EpisodeFile* file);

}  // namespace safevln
