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

// kR2r: R2R-like sentence plans with varied length and detail (instructions_r2r.cc), the
// default; kTemplated: the earlier fixed-clause generator, kept to reproduce earlier results.
enum class InstructionLanguage { kR2r, kTemplated };
// "r2r" | "templated"; nullopt otherwise.
std::optional<InstructionLanguage> ParseInstructionLanguage(const std::string& text);
const char* InstructionLanguageName(InstructionLanguage l);

struct InstructionConfig {
  InstructionLanguage language = InstructionLanguage::kTemplated;
  float landmark_radius_m = 1.5f;  // objects this close (horizontally) to a segment qualify
  float stop_radius_m = 1.5f;      // stop landmark: object this close to the goal
  float room_margin_m = 0.15f;     // path points closer than this to a room edge are "between"
  float sample_step_m = 0.1f;      // path sampling for room changes
  int min_words = 10;              // templated: every text; r2r: the shortest
  int max_words = 40;              // templated only
  // r2r: target lengths are drawn from a log-normal with R2R-CE val_unseen's mean and sd
  // (26.6 +- 11.5 words), clamped to [min_words, r2r_max_words].
  float r2r_mean_words = 26.6f;
  float r2r_sd_words = 11.5f;
  int r2r_max_words = 80;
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
  // kPassObject: +1 the object is left of the walking direction, -1 right, 0 straight ahead.
  int side = 0;
};

struct PathDescription {
  std::vector<Vec3f> points;        // the path's floor points (DescribePath's input)
  std::vector<int> rooms;           // rooms passed in order (consecutive duplicates removed)
  std::vector<int> nearby_objects;  // objects within landmark_radius_m of the path (any room)
  std::vector<PathEvent> events;    // in path order, ending with kStop
};

// `points` are the floor positions of the path (start first, goal last, >= 2 points);
// `start_yaw` the agent's initial heading.
PathDescription DescribePath(const SceneSemantics& semantics, const std::vector<Vec3f>& points,
                             float start_yaw, const InstructionConfig& config = {});

// A turn the text names: at path point `vertex` (0 = the start), to `direction`.
struct NamedTurn {
  int vertex = 0;
  std::string direction;  // "left" | "right" | "around"
  bool operator==(const NamedTurn& o) const {
    return vertex == o.vertex && direction == o.direction;
  }
};
// A side the text names for a landmark ("on your left").
struct NamedSide {
  int object = -1;
  std::string side;  // "left" | "right"
  bool operator==(const NamedSide& o) const { return object == o.object && side == o.side; }
};

struct GeneratedInstruction {
  std::string text;
  std::vector<int> rooms_named;    // room ids whose type the text names
  std::vector<int> objects_named;  // object indices whose class the text names
  // r2r only (what the grounding checker verifies against the path's geometry):
  std::vector<NamedTurn> turns_named;
  std::vector<NamedSide> sides_named;
  int stop_object = -1;  // the object the stop phrase names (-1: a room or "there")
  // Sorts rooms_named and objects_named and drops repeats (both generators collect them in
  // text order).
  void SortNamed();
};

// `count` pairwise different instructions (fewer only if the variants run out).
std::vector<GeneratedInstruction> GenerateInstructions(const SceneSemantics& semantics,
                                                       const PathDescription& path, int count,
                                                       Rng& rng,
                                                       const InstructionConfig& config = {});

// The r2r generator (GenerateInstructions dispatches on config.language).
std::vector<GeneratedInstruction> GenerateR2rInstructions(const SceneSemantics& semantics,
                                                          const PathDescription& path, int count,
                                                          Rng& rng,
                                                          const InstructionConfig& config);

// Words of `text` as R2R counts them (Tokenize() without punctuation).
int CountWords(const std::string& text);

// Every phrase the generator uses to name a room type or an object class, with the canonical
// type/class it stands for, so that checks can find each mention in a text.
struct LexiconEntry {
  std::string phrase;     // e.g. "couch"
  std::string canonical;  // e.g. "sofa"
  bool is_room = false;
};
// Extra names of the r2r generator, per canonical class or room type ("couch", "sofa",
// "lounge", ...); the templated generator's synonyms are a subset.
const std::vector<std::string>& R2rNames(const std::string& canonical);
// Entries for the given room types and object classes (the names themselves plus synonyms).
std::vector<LexiconEntry> InstructionLexicon(const std::vector<std::string>& room_types,
                                             const std::vector<std::string>& object_classes);
// Canonical names mentioned in `text`, longest phrase first (so "kitchen counter" is an
// object, not the room "kitchen").
std::vector<LexiconEntry> FindMentions(const std::string& text,
                                       const std::vector<LexiconEntry>& lexicon);

}  // namespace safevln
