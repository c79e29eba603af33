// Schema validation of R2R-CE episode files: every problem is collected with the episode
// (index and id) and the field path so that a user can fix a hand-made file in one pass.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace safevln {

struct SchemaError {
  std::string file;
  int episode_index = -1;  // position in "episodes"; -1 for top-level / vocab problems
  bool has_episode_id = false;
  long long episode_id = 0;
  std::string field;  // e.g. "start_rotation", "goals[0].position", "instruction_vocab.num_vocab"
  std::string problem;

  // "episode 1234 (index 7): start_rotation", "episode at index 7: ...", or just the field.
  std::string Where() const;
  // "<file>: <Where()>: <problem>", one line.
  std::string Message() const;
};

// Allowed deviation of |q| from 1 for start_rotation.
constexpr double kUnitQuaternionTolerance = 1e-3;
// Positions farther than this from the origin on any axis (m) are no place in a building (real
// R2R-CE coordinates stay within 32 m); without the scene, this is what catches e.g. a start at
// 1e30. CheckEpisodePlacement checks positions against the scene itself.
constexpr double kMaxCoordinateM = 1e4;

// Checks the whole document: top-level object, "episodes" array, each episode's fields (types,
// finite numbers, 3-vectors within kMaxCoordinateM, unit [x, y, z, w] quaternion, goal radius
// > 0, geodesic distance >= 0, non-empty goals and reference_path,
// integer tokens within the vocab) and a self-consistent "instruction_vocab". Unknown extra
// fields are allowed (and not preserved by the writer). Returns every problem found.
std::vector<SchemaError> ValidateEpisodes(const nlohmann::json& doc, const std::string& file);

}  // namespace safevln
