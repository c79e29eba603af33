#include "safevln/data/data_check.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>

#include "py_json.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/data/episode.h"
#include "safevln/data/episode_placement.h"

namespace safevln {
namespace {

using nlohmann::json;

bool VocabUsable(const json& doc, const std::vector<SchemaError>& errors) {
  if (!doc.is_object() || !doc.contains("instruction_vocab")) return false;
  return std::none_of(errors.begin(), errors.end(), [](const SchemaError& e) {
    return e.episode_index < 0 && e.field.rfind("instruction_vocab", 0) == 0;
  });
}

// The instruction's text and tokens when both have the right types, else nullptr.
const json* ComparableInstruction(const json& ep) {
  if (!ep.is_object()) return nullptr;
  const auto it = ep.find("instruction");
  if (it == ep.end() || !it->is_object()) return nullptr;
  const auto text = it->find("instruction_text");
  const auto toks = it->find("instruction_tokens");
  if (text == it->end() || !text->is_string() || toks == it->end() || !toks->is_array()) {
    return nullptr;
  }
  for (const json& t : *toks) {
    if (!t.is_number_integer()) return nullptr;
  }
  return &*it;
}

std::vector<int> WithoutTrailingPad(std::vector<int> tokens, int pad) {
  while (!tokens.empty() && tokens.back() == pad) tokens.pop_back();
  return tokens;
}

std::vector<SchemaError> PlacementErrors(const EpisodeFile& episodes, const std::string& file,
                                         const std::string& scenes_dir) {
  std::vector<size_t> all(episodes.episodes.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  return CheckEpisodePlacement(episodes, all, file, [&](const std::string& scene_id) {
    const std::string mesh = scenes_dir + "/" + scene_id;  // SceneResolver's rule
    return SceneFiles{mesh, mesh.substr(0, mesh.find_last_of('.')) + ".navmesh"};
  });
}

std::string Join(const std::vector<int>& v, size_t from, size_t count) {
  std::string s;
  for (size_t k = from; k < std::min(v.size(), from + count); ++k) {
    s += (k > from ? " " : "") + std::to_string(v[k]);
  }
  return s;
}

std::string MismatchLine(const DataCheckReport& r, const TokenMismatch& m) {
  const size_t from = static_cast<size_t>(std::max(0, m.first_difference - 2));
  std::ostringstream s;
  s << r.file << ": episode " << m.episode_id << " (index " << m.episode_index
    << "): instruction.instruction_tokens: differ from the tokenized text at position "
    << m.first_difference << " (file length " << m.in_file.size() << "): file ["
    << Join(m.in_file, from, 8) << " ...] vs expected [" << Join(m.expected, from, 8)
    << " ...]; text \"" << m.text << "\"";
  return s.str();
}

}  // namespace

void DataCheckOptions::Validate() const {
  if (instruction_length <= 0) {
    throw ConfigError("instruction_length",
                      "must be positive, got " + std::to_string(instruction_length));
  }
}

DataCheckReport CheckEpisodeDocument(const json& doc, const std::string& file,
                                     const DataCheckOptions& opt) {
  opt.Validate();
  DataCheckReport r;
  r.file = file;
  r.schema_errors = ValidateEpisodes(doc, file);
  if (!doc.is_object() || !doc.contains("episodes") || !doc["episodes"].is_array()) return r;
  const json& eps = doc["episodes"];
  r.num_episodes = static_cast<int>(eps.size());
  if (!opt.scenes_dir.empty() && r.schema_errors.empty()) {
    r.scenes_checked = true;
    const EpisodeFile episodes = EpisodesFromJson(doc, file);
    r.placement_errors = PlacementErrors(episodes, file, opt.scenes_dir);
    const std::string meta_file = file.substr(0, file.find(".json")) + "_meta.json.gz";
    if (r.placement_errors.empty() && FileExists(meta_file)) {
      r.grounding =
          CheckInstructionGrounding(episodes, ReadJsonFile(meta_file), meta_file, opt.scenes_dir);
      r.grounding_checked = r.grounding.instructions > 0;
    }
  }
  if (!VocabUsable(doc, r.schema_errors)) return r;
  const Vocab vocab =
      Vocab::FromWordList(doc["instruction_vocab"]["word_list"].get<std::vector<std::string>>());
  for (int i = 0; i < r.num_episodes; ++i) {
    const json& ep = eps[static_cast<size_t>(i)];
    const json* ins = ComparableInstruction(ep);
    if (ins == nullptr) continue;
    ++r.num_tokenized;
    TokenMismatch m;
    m.text = (*ins)["instruction_text"].get<std::string>();
    m.in_file = (*ins)["instruction_tokens"].get<std::vector<int>>();
    // Long enough for an unpadded file's full token list; a padded file's is truncated.
    const int length = std::max(opt.instruction_length, static_cast<int>(m.in_file.size()));
    m.expected = InstructionTokens(vocab, m.text, length);
    if (WithoutTrailingPad(m.in_file, vocab.pad_index) ==
        WithoutTrailingPad(m.expected, vocab.pad_index)) {
      continue;
    }
    const auto diff =
        std::mismatch(m.in_file.begin(), m.in_file.end(), m.expected.begin(), m.expected.end());
    m.first_difference = static_cast<int>(diff.first - m.in_file.begin());
    m.episode_index = i;
    const auto id = ep.find("episode_id");
    m.episode_id = id != ep.end() && id->is_number_integer() ? id->get<long long>() : -1;
    r.token_mismatches.push_back(std::move(m));
  }
  return r;
}

DataCheckReport CheckEpisodeFile(const std::string& path, const DataCheckOptions& opt) {
  return CheckEpisodeDocument(detail::ReadPythonJsonFile(path), path, opt);
}

std::string FormatCheckReport(const DataCheckReport& r, int max_problems) {
  std::ostringstream s;
  s << r.file << ": " << r.num_episodes << " episodes, " << r.schema_errors.size()
    << " schema errors, " << r.token_mismatches.size() << " token mismatches (" << r.num_tokenized
    << " instructions re-tokenized)";
  if (r.scenes_checked) s << ", " << r.placement_errors.size() << " placement errors";
  if (r.grounding_checked) {
    s << ", " << r.grounding.instructions_grounded << " of " << r.grounding.instructions
      << " instructions grounded (" << r.grounding.claims << " claims checked)";
  }
  s << (r.ok() ? ": OK" : ": FAILED") << "\n";
  const size_t cap = static_cast<size_t>(std::max(0, max_problems));
  for (size_t k = 0; k < std::min(cap, r.schema_errors.size()); ++k) {
    s << "  " << r.schema_errors[k].Message() << "\n";
  }
  if (r.schema_errors.size() > cap)
    s << "  ... " << r.schema_errors.size() - cap << " more schema errors\n";
  for (size_t k = 0; k < std::min(cap, r.token_mismatches.size()); ++k) {
    s << "  " << MismatchLine(r, r.token_mismatches[k]) << "\n";
  }
  if (r.token_mismatches.size() > cap) {
    s << "  ... " << r.token_mismatches.size() - cap << " more token mismatches\n";
  }
  for (size_t k = 0; k < std::min(cap, r.placement_errors.size()); ++k) {
    s << "  " << r.placement_errors[k].Message() << "\n";
  }
  if (r.placement_errors.size() > cap) {
    s << "  ... " << r.placement_errors.size() - cap << " more placement errors\n";
  }
  for (size_t k = 0; k < std::min(cap, r.grounding.problems.size()); ++k) {
    s << "  " << r.grounding.problems[k] << "\n";
  }
  if (r.grounding.problems.size() > cap) {
    s << "  ... " << r.grounding.problems.size() - cap << " more grounding problems\n";
  }
  return s.str();
}

json CheckReportToJson(const DataCheckReport& r, int max_problems) {
  const size_t cap = static_cast<size_t>(std::max(0, max_problems));
  json j;
  j["file"] = r.file;
  j["ok"] = r.ok();
  j["num_episodes"] = r.num_episodes;
  j["num_tokenized"] = r.num_tokenized;
  j["num_schema_errors"] = r.schema_errors.size();
  j["num_token_mismatches"] = r.token_mismatches.size();
  j["schema_errors"] = json::array();
  for (size_t k = 0; k < std::min(cap, r.schema_errors.size()); ++k) {
    j["schema_errors"].push_back(r.schema_errors[k].Message());
  }
  j["token_mismatches"] = json::array();
  for (size_t k = 0; k < std::min(cap, r.token_mismatches.size()); ++k) {
    const TokenMismatch& m = r.token_mismatches[k];
    j["token_mismatches"].push_back({{"episode_index", m.episode_index},
                                     {"episode_id", m.episode_id},
                                     {"first_difference", m.first_difference},
                                     {"in_file", m.in_file},
                                     {"expected", m.expected},
                                     {"text", m.text}});
  }
  if (r.scenes_checked) {
    j["num_placement_errors"] = r.placement_errors.size();
    j["placement_errors"] = json::array();
    for (size_t k = 0; k < std::min(cap, r.placement_errors.size()); ++k) {
      j["placement_errors"].push_back(r.placement_errors[k].Message());
    }
  }
  if (r.grounding_checked) {
    j["grounding"] = {{"instructions", r.grounding.instructions},
                      {"instructions_grounded", r.grounding.instructions_grounded},
                      {"claims", r.grounding.claims},
                      {"num_problems", r.grounding.problems.size()},
                      {"problems", json::array()}};
    for (size_t k = 0; k < std::min(cap, r.grounding.problems.size()); ++k) {
      j["grounding"]["problems"].push_back(r.grounding.problems[k]);
    }
  }
  return j;
}

}  // namespace safevln
