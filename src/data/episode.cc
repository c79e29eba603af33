#include "safevln/data/episode.h"

#include <nlohmann/json.hpp>

#include "py_json.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/data/schema.h"

namespace safevln {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

Vec3f ToVec3(const json& j) {
  return Vec3f(j[0].get<float>(), j[1].get<float>(), j[2].get<float>());
}

ordered_json FromVec3(const Vec3f& v) {
  return ordered_json::array({detail::Widen(v.x()), detail::Widen(v.y()), detail::Widen(v.z())});
}

// Assumes `j` passed ValidateEpisodes.
Episode ParseEpisode(const json& j) {
  Episode e;
  e.episode_id = j["episode_id"].get<int>();
  e.trajectory_id = j["trajectory_id"].get<int>();
  e.scene_id = j["scene_id"].get<std::string>();
  e.start_position = ToVec3(j["start_position"]);
  const json& q = j["start_rotation"];  // [x, y, z, w]
  e.start_rotation =
      Quatf(q[3].get<float>(), q[0].get<float>(), q[1].get<float>(), q[2].get<float>());
  for (const json& g : j["goals"])
    e.goals.push_back({ToVec3(g["position"]), g["radius"].get<float>()});
  e.instruction.instruction_text = j["instruction"]["instruction_text"].get<std::string>();
  e.instruction.instruction_tokens = j["instruction"]["instruction_tokens"].get<std::vector<int>>();
  for (const json& p : j["reference_path"]) e.reference_path.push_back(ToVec3(p));
  e.geodesic_distance = j["info"]["geodesic_distance"].get<double>();
  return e;
}

ordered_json EpisodeToJson(const Episode& e) {
  ordered_json j;
  j["episode_id"] = e.episode_id;
  j["trajectory_id"] = e.trajectory_id;
  j["scene_id"] = e.scene_id;
  j["start_position"] = FromVec3(e.start_position);
  const Quatf& q = e.start_rotation;
  j["start_rotation"] = ordered_json::array(
      {detail::Widen(q.x()), detail::Widen(q.y()), detail::Widen(q.z()), detail::Widen(q.w())});
  j["info"] = ordered_json::object({{"geodesic_distance", e.geodesic_distance}});
  j["goals"] = ordered_json::array();
  for (const Goal& g : e.goals) {
    ordered_json gj;
    gj["position"] = FromVec3(g.position);
    gj["radius"] = detail::Widen(g.radius);
    j["goals"].push_back(std::move(gj));
  }
  ordered_json ins;
  ins["instruction_text"] = e.instruction.instruction_text;
  ins["instruction_tokens"] = e.instruction.instruction_tokens;
  j["instruction"] = std::move(ins);
  j["reference_path"] = ordered_json::array();
  for (const Vec3f& p : e.reference_path) j["reference_path"].push_back(FromVec3(p));
  return j;
}

ordered_json VocabToJson(const Vocab& v) {
  // word2idx_dict / stoi in index order, which is the insertion order Python wrote.
  ordered_json w2i = ordered_json::object();
  for (size_t i = 0; i < v.word_list.size(); ++i)
    w2i[v.word_list[i]] = v.word2idx.at(v.word_list[i]);
  ordered_json j;
  j["word_list"] = v.word_list;
  j["word2idx_dict"] = w2i;
  j["stoi"] = w2i;
  j["itos"] = v.word_list;
  j["num_vocab"] = v.num_vocab;
  j["UNK_INDEX"] = v.unk_index;
  j["PAD_INDEX"] = v.pad_index;
  return j;
}

}  // namespace

bool Episode::operator==(const Episode& o) const {
  return episode_id == o.episode_id && trajectory_id == o.trajectory_id && scene_id == o.scene_id &&
         start_position == o.start_position &&
         start_rotation.coeffs() == o.start_rotation.coeffs() && goals == o.goals &&
         instruction == o.instruction && reference_path == o.reference_path &&
         geodesic_distance == o.geodesic_distance;
}

std::string SceneName(const Episode& e) {
  const auto slash = e.scene_id.find_last_of('/');
  std::string base = slash == std::string::npos ? e.scene_id : e.scene_id.substr(slash + 1);
  const auto dot = base.find('.');
  return dot == std::string::npos ? base : base.substr(0, dot);
}

EpisodeFile EpisodesFromJson(const json& doc, const std::string& file) {
  const auto errors = ValidateEpisodes(doc, file);
  if (!errors.empty()) ThrowInput(file, errors.front().Where(), errors.front().problem);
  EpisodeFile out;
  const json& v = doc["instruction_vocab"];
  out.vocab = Vocab::FromWordList(v["word_list"].get<std::vector<std::string>>());
  out.vocab.unk_index = v["UNK_INDEX"].get<int>();
  out.vocab.pad_index = v["PAD_INDEX"].get<int>();
  const json& eps = doc["episodes"];
  out.episodes.reserve(eps.size());
  for (const json& e : eps) out.episodes.push_back(ParseEpisode(e));
  return out;
}

EpisodeFile ReadEpisodes(const std::string& path) {
  return EpisodesFromJson(detail::ReadPythonJsonFile(path), path);
}

std::string EpisodesToText(const EpisodeFile& file) {
  ordered_json doc;
  doc["episodes"] = ordered_json::array();
  for (const Episode& e : file.episodes) doc["episodes"].push_back(EpisodeToJson(e));
  doc["instruction_vocab"] = VocabToJson(file.vocab);
  return detail::DumpPython(doc);
}

void WriteEpisodes(const std::string& path, const EpisodeFile& file) {
  WriteFileAtomic(path, EpisodesToText(file));
}

}  // namespace safevln
