// `safevln data check`: schema validation plus re-tokenisation of every instruction with the
// file's own vocab, reported as data (the CLI only prints it).
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "safevln/data/instruction_grounding.h"
#include "safevln/data/schema.h"
#include "safevln/data/vocab.h"

namespace safevln {

// Tokens are compared without their trailing pad tokens (PAD_INDEX of the file's vocab), so
// files padded to instruction_length (VLN-CE's preprocessed release) and unpadded ones (the raw
// release) both match their texts.
struct TokenMismatch {
  int episode_index = 0;
  long long episode_id = 0;
  int first_difference = 0;   // first position where the arrays differ
  std::vector<int> in_file;   // instruction_tokens as stored
  std::vector<int> expected;  // InstructionTokens(vocab, text, instruction_length) (padded)
  std::string text;
};

struct DataCheckOptions {
  int instruction_length = kInstructionLength;  // length padded files have (longer: truncated)
  // When set, starts and goals are also checked against the scenes (CheckEpisodePlacement):
  // <scenes_dir>/<scene_id> and the .navmesh beside it, as `eval` resolves them.
  std::string scenes_dir;
  void Validate() const;
};

struct DataCheckReport {
  std::string file;
  int num_episodes = 0;
  int num_tokenized = 0;  // episodes whose tokens could be compared (valid instruction + vocab)
  std::vector<SchemaError> schema_errors;
  std::vector<TokenMismatch> token_mismatches;
  bool scenes_checked = false;                // placement ran (scenes_dir set, schema valid)
  std::vector<SchemaError> placement_errors;  // start / goal outside the scene or off its navmesh
  // With scenes_dir and a <stem>_meta.json.gz beside the file that records r2r claims: the
  // grounding checker's result (instruction_grounding.h).
  bool grounding_checked = false;
  GroundingReport grounding;
  bool ok() const {
    return schema_errors.empty() && token_mismatches.empty() && placement_errors.empty() &&
           grounding.problems.empty();
  }
};

// Reads `path` (json or json.gz); gzip/JSON failures throw InputError, everything else is
// collected in the report.
DataCheckReport CheckEpisodeFile(const std::string& path, const DataCheckOptions& opt = {});
DataCheckReport CheckEpisodeDocument(const nlohmann::json& doc, const std::string& file,
                                     const DataCheckOptions& opt = {});

// Human-readable summary with the first `max_problems` problems of each kind.
std::string FormatCheckReport(const DataCheckReport& r, int max_problems = 5);
// Machine-readable summary: {file, ok, num_episodes, num_tokenized, num_schema_errors,
// num_token_mismatches, schema_errors: [message...], token_mismatches: [{...}]}, plus
// num_placement_errors and placement_errors: [message...] when the scenes were checked.
nlohmann::json CheckReportToJson(const DataCheckReport& r, int max_problems = 5);

}  // namespace safevln
