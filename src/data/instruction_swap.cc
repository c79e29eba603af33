#include "safevln/data/instruction_swap.h"

#include <algorithm>
#include <map>
#include <vector>

namespace safevln {

std::optional<InstructionSource> ParseInstructionSource(const std::string& text) {
  if (text == "original") return InstructionSource::kOriginal;
  if (text == "shuffled") return InstructionSource::kShuffled;
  if (text == "blank") return InstructionSource::kBlank;
  return std::nullopt;
}

const char* InstructionSourceName(InstructionSource s) {
  switch (s) {
    case InstructionSource::kShuffled:
      return "shuffled";
    case InstructionSource::kBlank:
      return "blank";
    case InstructionSource::kOriginal:
      break;
  }
  return "original";
}

InstructionSwapStats ShuffleInstructionsWithinScenes(EpisodeFile* file) {
  // scene -> trajectory -> indices of its episodes, by episode id.
  std::map<std::string, std::map<int, std::vector<size_t>>> paths;
  std::vector<Episode>& eps = file->episodes;
  for (size_t i = 0; i < eps.size(); ++i) paths[eps[i].scene_id][eps[i].trajectory_id].push_back(i);
  std::vector<Instruction> swapped(eps.size());
  InstructionSwapStats stats;
  for (auto& [scene, by_path] : paths) {
    std::vector<std::vector<size_t>*> order;
    for (auto& [trajectory, members] : by_path) {
      std::sort(members.begin(), members.end(),
                [&](size_t a, size_t b) { return eps[a].episode_id < eps[b].episode_id; });
      order.push_back(&members);
    }
    for (size_t p = 0; p < order.size(); ++p) {
      const std::vector<size_t>& next = *order[(p + 1) % order.size()];
      for (size_t k = 0; k < order[p]->size(); ++k) {
        const size_t i = (*order[p])[k];
        swapped[i] = eps[next[k % next.size()]].instruction;
        (order.size() > 1 ? stats.changed : stats.unchanged) += 1;
      }
    }
  }
  for (size_t i = 0; i < eps.size(); ++i) eps[i].instruction = std::move(swapped[i]);
  return stats;
}

InstructionSwapStats BlankInstructions(EpisodeFile* file) {
  for (Episode& e : file->episodes) {
    e.instruction.instruction_text.clear();
    std::fill(e.instruction.instruction_tokens.begin(), e.instruction.instruction_tokens.end(), 0);
  }
  return {static_cast<int>(file->episodes.size()), 0};
}

InstructionSwapStats ApplyInstructionSource(InstructionSource source, EpisodeFile* file) {
  switch (source) {
    case InstructionSource::kShuffled:
      return ShuffleInstructionsWithinScenes(file);
    case InstructionSource::kBlank:
      return BlankInstructions(file);
    case InstructionSource::kOriginal:
      break;
  }
  return {0, static_cast<int>(file->episodes.size())};
}

}  // namespace safevln
