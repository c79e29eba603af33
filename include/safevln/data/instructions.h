// R2R-style instructions generated from what a path really passes: the rooms it leaves and
// enters (room footprints under densely sampled path points), landmark objects within
// `landmark_radius_m` of its segments in the room the agent is in, the turns between
// consecutive edges (and from the start heading to the first edge), and a stop landmark near
// the goal. Text is lower-case words with "," and "." like R2R, 10-40 words.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "safevln/core/rng.h"
#include "safevln/data/scene_semantics.h"

namespace safevln {

struct InstructionConfig {
  float landmark_radius_m = 1.5f;  // objects this close (horizontally) to a segment qualify
  float stop_radius_m = 1.5f;      // stop landmark: object this close to the goal
  float room_margin_m = 0.15f;     // path points closer than this to a room edge are "between"
  float sample_step_m = 0.1f;      // path sampling for room changes
  int min_words = 10;
  int max_words = 40;
  void Validate() const;
};

enum class TurnKind { kStraight, kSlightLeft, kSlightRight, kLeft, kRight, kAround };
// Signed heading change (rad, counter-clockwise = left, like yaw) -> kind: |a| < 20 deg
// straight, < 50 deg slight, < 140 deg left/right, else around.
TurnKind ClassifyTurn(double delta_yaw_rad);

struct PathEvent {
  enum class Kind { kStartTurn, kLeaveRoom, kEnterRoom, kPassObject, kTurn, kStop };
  Kind kind = Kind::kTurn;
  int vertex = 0;  // index of the path point where it happens (segment start)
  TurnKind turn = TurnKind::kStraight;
  int room_id = -1;  // kLeaveRoom / kEnterRoom / kStop without a landmark
  int object = -1;   // index into SceneSemantics::objects (kPassObject, kStop)
};

struct PathDescription {
  std::vector<int> rooms;           // rooms passed in order (consecutive duplicates removed)
  std::vector<int> nearby_objects;  // objects within landmark_radius_m of the path (any room)
  std::vector<PathEvent> events;    // in path order, ending with kStop
};

// `points` are the floor positions of the path (start first, goal last, >= 2 points);
// `start_yaw` the agent's initial heading.
PathDescription DescribePath(const SceneSemantics& semantics, const std::vector<Vec3f>& points,
                             float start_yaw, const InstructionConfig& config = {});

struct GeneratedInstruction {
  std::string text;
  std::vector<int> rooms_named;    // room ids whose type the text names
  std::vector<int> objects_named;  // object indices whose class the text names
};

// `count` pairwise different instructions (fewer only if the variants run out).
std::vector<GeneratedInstruction> GenerateInstructions(const SceneSemantics& semantics,
                                                       const PathDescription& path, int count,
                                                       Rng& rng,
                                                       const InstructionConfig& config = {});

// Words of `text` as R2R counts them (Tokenize() without punctuation).
int CountWords(const std::string& text);

// Every phrase the generator uses to name a room type or an object class, with the canonical
// type/class it stands for, so that checks can find each mention in a text.
struct LexiconEntry {
  std::string phrase;     // e.g. "couch"
  std::string canonical;  // e.g. "sofa"
  bool is_room = false;
};
// Entries for the given room types and object classes (the names themselves plus synonyms).
std::vector<LexiconEntry> InstructionLexicon(const std::vector<std::string>& room_types,
                                             const std::vector<std::string>& object_classes);
// Canonical names mentioned in `text`, longest phrase first (so "kitchen counter" is an
// object, not the room "kitchen").
std::vector<LexiconEntry> FindMentions(const std::string& text,
                                       const std::vector<LexiconEntry>& lexicon);

}  // namespace safevln
