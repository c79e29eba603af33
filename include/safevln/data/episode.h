// R2R-CE episode files ({split}.json.gz): types mirroring the file layout, reader and writer.
// Layout (VLN-CE, habitat-lab): {"episodes": [{episode_id, trajectory_id, scene_id,
// start_position [x,y,z], start_rotation [x,y,z,w], info {geodesic_distance},
// goals [{position, radius}], instruction {instruction_text, instruction_tokens},
// reference_path [[x,y,z], ...]}], "instruction_vocab": {word_list, word2idx_dict, stoi, itos,
// num_vocab, UNK_INDEX, PAD_INDEX}}. Positions are in the Habitat frame (y up).
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "safevln/core/math.h"
#include "safevln/data/vocab.h"

namespace safevln {

struct Goal {
  Vec3f position = Vec3f::Zero();
  float radius = 3.0f;  // R2R-CE always writes 3.0; success uses its own 3 m threshold
  bool operator==(const Goal& o) const { return position == o.position && radius == o.radius; }
};

struct Instruction {
  std::string instruction_text;
  std::vector<int> instruction_tokens;  // vocab ids, right-padded with 0 to kInstructionLength
  bool operator==(const Instruction& o) const {
    return instruction_text == o.instruction_text && instruction_tokens == o.instruction_tokens;
  }
};

struct Episode {
  int episode_id = 0;
  int trajectory_id = 0;
  std::string scene_id;  // "mp3d/<scan>/<scan>.glb"
  Vec3f start_position = Vec3f::Zero();
  // The file stores [x, y, z, w]; Eigen's constructor order is (w, x, y, z).
  Quatf start_rotation = Quatf::Identity();
  std::vector<Goal> goals;
  Instruction instruction;
  std::vector<Vec3f> reference_path;  // start and goal included
  double geodesic_distance = 0.0;     // info.geodesic_distance

  bool operator==(const Episode& o) const;
  bool operator!=(const Episode& o) const { return !(*this == o); }
};

struct EpisodeFile {
  std::vector<Episode> episodes;
  Vocab vocab;  // instruction_vocab
};

// "<scan>" of "mp3d/<scan>/<scan>.glb" (the file stem of scene_id).
std::string SceneName(const Episode& e);

// Reads a .json or .json.gz episode file. Throws InputError naming the file, the episode and
// the field of the first schema problem (see ValidateEpisodes), or the gzip/JSON failure.
EpisodeFile ReadEpisodes(const std::string& path);
// Parses an already-loaded document; `file` names it in errors.
EpisodeFile EpisodesFromJson(const nlohmann::json& doc, const std::string& file);

// Serialises in the exact R2R-CE layout and key order with Python json.dumps separators
// (", ", ": "), so equal inputs give identical bytes. Numbers are written as the shortest text
// that reads back to the same value (floats widened to double, as the original files did).
std::string EpisodesToText(const EpisodeFile& file);
// Writes atomically; gzip (mtime 0, deterministic) when the path ends in ".gz".
void WriteEpisodes(const std::string& path, const EpisodeFile& file);

}  // namespace safevln
