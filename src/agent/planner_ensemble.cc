// Writing an ensemble model directory (see planner_ensemble.h).
#include "safevln/agent/planner_ensemble.h"

#include <algorithm>
#include <cstdio>

#include "safevln/agent/learned_planner.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/data/episode.h"

namespace safevln {
namespace {

// planner.ckpt, planner_2.ckpt, ... of one model directory.
std::vector<std::string> PlannerFiles(const std::string& dir) {
  std::vector<std::string> files = {dir + "/" + kPlannerFile};
  for (int k = 2; FileExists(dir + "/" + EnsemblePlannerFile(k)); ++k) {
    files.push_back(dir + "/" + EnsemblePlannerFile(k));
  }
  return files;
}

void RequireSameBytes(const std::string& reference, const std::string& candidate) {
  if (ReadFileBytes(reference) != ReadFileBytes(candidate)) {
    ThrowInput(candidate, "encoder",
               "ensemble members must share their encoders; this file differs from " + reference);
  }
}

// The members' common training vocabulary: their vocab.json files must agree; an ensemble gets
// one only when every member has one (a member without it may have read other words).
std::optional<Vocab> CommonVocab(const std::vector<std::string>& dirs,
                                 const std::vector<std::optional<Vocab>>& vocabs) {
  for (size_t i = 1; i < vocabs.size(); ++i) {
    if (!vocabs[i] || !vocabs.front()) continue;
    const std::string diff = VocabDifference(*vocabs[i], *vocabs.front());
    if (!diff.empty()) {
      ThrowInput(dirs[i] + "/" + kVocabFile, "instruction_vocab",
                 "ensemble members must share their training vocabulary: " + diff + " (" +
                     dirs.front() + "/" + kVocabFile + ")");
    }
  }
  for (const auto& v : vocabs) {
    if (!v) return std::nullopt;
  }
  return vocabs.front();
}

}  // namespace

int WritePlannerEnsemble(const std::vector<std::string>& member_dirs, const std::string& out_dir,
                         nlohmann::json manifest) {
  if (member_dirs.empty()) ThrowInput(out_dir, "members", "at least one member directory");
  std::vector<std::string> planners;
  nlohmann::json members = nlohmann::json::array();
  std::vector<std::optional<Vocab>> vocabs;
  for (const std::string& dir : member_dirs) {
    const LearnedAgentModels m = LoadLearnedAgentModels(dir);  // validates every file
    for (const char* f : {kRgbEncoderFile, kDepthEncoderFile}) {
      RequireSameBytes(member_dirs.front() + "/" + f, dir + "/" + f);
    }
    for (const std::string& p : PlannerFiles(dir)) planners.push_back(p);
    members.push_back({{"dir", dir}, {"manifest", m.manifest}});
    vocabs.push_back(m.vocab);
  }
  const std::optional<Vocab> vocab = CommonVocab(member_dirs, vocabs);
  // Read everything first: out_dir may be one of the members.
  std::vector<std::string> planner_bytes;
  for (const std::string& p : planners) planner_bytes.push_back(ReadFileBytes(p));
  const std::string rgb = ReadFileBytes(member_dirs.front() + "/" + kRgbEncoderFile);
  const std::string depth = ReadFileBytes(member_dirs.front() + "/" + kDepthEncoderFile);
  MakeDirs(out_dir);
  std::remove((out_dir + "/manifest.json").c_str());
  const int count = static_cast<int>(planners.size());
  for (int k = std::max(2, count + 1); FileExists(out_dir + "/" + EnsemblePlannerFile(k)); ++k) {
    std::remove((out_dir + "/" + EnsemblePlannerFile(k)).c_str());
  }
  for (int i = 0; i < count; ++i) {
    const std::string name = i == 0 ? kPlannerFile : EnsemblePlannerFile(i + 1);
    WriteFileAtomic(out_dir + "/" + name, planner_bytes[i]);
  }
  WriteFileAtomic(out_dir + "/" + kRgbEncoderFile, rgb);
  WriteFileAtomic(out_dir + "/" + kDepthEncoderFile, depth);
  std::remove((out_dir + "/" + kVocabFile).c_str());
  if (vocab) WriteEpisodes(out_dir + "/" + kVocabFile, EpisodeFile{{}, *vocab});
  manifest["members"] = members;
  manifest["planners"] = count;
  WriteJsonFile(out_dir + "/manifest.json", manifest);
  return count;
}

}  // namespace safevln
