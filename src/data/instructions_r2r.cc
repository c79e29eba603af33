// R2R-like instructions (InstructionLanguage::kR2r): a sentence plan over what the path passes
// (rooms, doorways, landmarks with their colour and side, turns anchored at landmarks, the stop
// landmark), realised at a detail level chosen to meet a target length drawn from R2R-CE's
// length distribution. The phrase inventory follows the categories of R2R's instructions
// (motion verbs, spatial relations, turns, ordinals, landmark nouns, stop phrases,
// connectives); every left/right/around the text says is recorded as a claim (turns_named,
// sides_named) for the grounding checker.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "safevln/data/instructions.h"

namespace safevln {
namespace {

using Choices = std::vector<const char*>;

std::string Pick(Rng& rng, const Choices& c) { return c[rng.UniformInt(c.size())]; }
bool Chance(Rng& rng, double p) { return rng.Bernoulli(p); }

const std::map<std::string, std::vector<std::string>>& NameTable() {
  static const std::map<std::string, std::vector<std::string>> kNames = {
      {"bed", {"bed"}},
      {"nightstand", {"nightstand", "night stand", "bedside table"}},
      {"wardrobe", {"wardrobe", "closet", "armoire"}},
      {"dresser", {"dresser", "chest of drawers"}},
      {"desk", {"desk", "writing desk", "work desk"}},
      {"office chair", {"office chair", "desk chair", "swivel chair"}},
      {"dining chair", {"chair", "dining chair", "wooden chair"}},
      {"bookcase", {"bookcase", "bookshelf", "book shelf"}},
      {"sofa", {"couch", "sofa", "settee"}},
      {"armchair", {"armchair", "arm chair", "easy chair"}},
      {"coffee table", {"coffee table", "low table"}},
      {"side table", {"side table", "end table", "little table"}},
      {"dining table", {"dining table", "table", "dinner table"}},
      {"tv stand", {"tv stand", "television stand", "entertainment center", "tv cabinet"}},
      {"kitchen counter", {"counter", "kitchen counter", "countertop"}},
      {"kitchen island", {"island", "kitchen island"}},
      {"wall cabinet", {"cabinets", "wall cabinets", "cupboards"}},
      {"wall shelf", {"shelf", "wall shelf", "shelves"}},
      {"fridge", {"fridge", "refrigerator"}},
      {"stove", {"stove", "oven", "cooker"}},
      {"bathtub", {"bathtub", "tub", "bath tub"}},
      {"toilet", {"toilet", "commode"}},
      {"sink", {"sink", "basin", "washbasin"}},
      {"washing machine", {"washing machine", "washer"}},
      {"plant", {"plant", "potted plant", "houseplant", "fern"}},
      {"floor lamp", {"lamp", "floor lamp", "standing lamp"}},
      {"coat rack", {"coat rack", "coat stand", "coat hanger"}},
      {"ottoman", {"ottoman", "footstool", "pouf"}},
      {"piano", {"piano", "upright piano"}},
      {"cabinet", {"cabinet", "cupboard", "sideboard"}},
      {"shoe rack", {"shoe rack", "shoe shelf"}},
      {"rug", {"rug", "carpet", "mat", "area rug"}},
      {"painting", {"painting", "picture", "artwork", "framed picture", "portrait"}},
      {"mirror", {"mirror", "wall mirror"}},
      {"television", {"tv", "television", "flat screen"}},
      {"towel rack", {"towel rack", "towel rail"}},
      {"fireplace", {"fireplace", "hearth"}},
      {"staircase", {"stairs", "staircase", "stairway", "flight of stairs"}},
      {"vase", {"vase", "urn"}},
      {"trash can", {"trash can", "garbage can", "bin", "wastebasket"}},
      {"umbrella stand", {"umbrella stand"}},
      {"clock", {"clock", "grandfather clock"}},
      {"statue", {"statue", "sculpture", "bust"}},
      {"bench", {"bench", "wooden bench"}},
      {"radiator", {"radiator", "heater"}},
      {"aquarium", {"aquarium", "fish tank"}},
      {"chest", {"chest", "trunk", "storage chest"}},
      {"window", {"window", "large window"}},
      {"curtains", {"curtains", "drapes"}},
      {"microwave", {"microwave", "microwave oven"}},
      {"globe", {"globe"}},
      {"basket", {"basket", "wicker basket"}},
      {"laundry basket", {"laundry basket", "clothes basket"}},
      {"stool", {"stool", "bar stool"}},
      {"rocking chair", {"rocking chair", "rocker"}},
      {"bean bag", {"bean bag", "beanbag chair"}},
      {"guitar", {"guitar"}},
      {"speaker", {"speaker", "loudspeaker"}},
      {"treadmill", {"treadmill"}},
      {"exercise bike", {"exercise bike", "stationary bike"}},
      {"ironing board", {"ironing board"}},
      {"dishwasher", {"dishwasher"}},
      {"water cooler", {"water cooler", "water dispenser"}},
      {"fan", {"fan", "standing fan"}},
      {"fire extinguisher", {"fire extinguisher"}},
      {"suitcase", {"suitcase", "luggage"}},
      {"boxes", {"boxes", "cardboard boxes", "stack of boxes"}},
      {"crib", {"crib", "baby crib", "cot"}},
      {"dog bed", {"dog bed", "pet bed"}},
      {"hamper", {"hamper", "clothes hamper"}},
      {"wine rack", {"wine rack"}},
      {"pillar", {"pillar", "column"}},
      {"shower", {"shower", "shower stall"}},
      {"bar", {"bar", "bar counter", "wet bar"}},
      {"pool table", {"pool table", "billiard table", "billiards table"}},
      {"ping pong table", {"ping pong table", "table tennis table"}},
      {"tree", {"tree", "indoor tree", "ficus"}},
      {"living room",
       {"living room", "lounge", "family room", "den", "sitting room", "front room"}},
      {"office", {"office", "study", "home office", "workroom"}},
      {"hallway", {"hallway", "hall", "corridor", "passage", "passageway", "foyer"}},
      {"bathroom", {"bathroom", "washroom", "restroom", "powder room"}},
      {"laundry", {"laundry room", "utility room", "laundry"}},
      {"bedroom", {"bedroom", "guest room", "bed room", "master bedroom"}},
      {"kitchen", {"kitchen", "kitchen area", "kitchenette"}},
      {"dining room", {"dining room", "dining area", "eating area"}},
  };
  return kNames;
}

class Phrases {
 public:
  Phrases(const SceneSemantics& sem, Rng& rng) : sem_(sem), rng_(rng) {}

  // "bathroom", sometimes with its size: "the small bathroom" (< 8 m2), "the large living
  // room" (> 25 m2), "the long hallway" (a hallway three times as long as wide).
  std::string RoomName(int id) {
    const Room& room = sem_.rooms[static_cast<size_t>(id)];
    const float w = room.bounds.max.x() - room.bounds.min.x();
    const float d = room.bounds.max.z() - room.bounds.min.z();
    std::string adjective;
    if (Chance(rng_, 0.25)) {
      if (room.type == "hallway" && std::max(w, d) > 3 * std::min(w, d)) {
        adjective = Pick(rng_, {"long ", "narrow "});
      } else if (w * d < 8.0f) {
        adjective = Pick(rng_, {"small ", "little ", "tiny "});
      } else if (w * d > 25.0f) {
        adjective = Pick(rng_, {"large ", "big ", "spacious "});
      }
    }
    return adjective + NameOf(room.type);
  }
  std::string NameOf(const std::string& canonical) {
    const std::vector<std::string>& names = R2rNames(canonical);
    return names.empty() ? canonical : names[rng_.UniformInt(names.size())];
  }
  // "the red couch" / "the large painting" / "the couch"; detail 0 never has an adjective.
  std::string Object(int id, int detail) {
    const SceneObject& o = sem_.objects[static_cast<size_t>(id)];
    std::string adjective;
    if (detail > 0 && !o.colour.empty() && Chance(rng_, detail > 1 ? 0.7 : 0.35)) {
      adjective = o.colour + " ";
    } else if (detail > 1 && Chance(rng_, 0.3)) {
      const float area =
          (o.bounds.max.x() - o.bounds.min.x()) * (o.bounds.max.z() - o.bounds.min.z());
      if (area > 1.5f) adjective = Pick(rng_, {"large ", "big ", "long "});
      if (area < 0.12f) adjective = Pick(rng_, {"small ", "little "});
    }
    return "the " + adjective + NameOf(o.class_name);
  }
  std::string Walk() {
    return Pick(rng_, {"walk", "walk", "walk", "go", "go", "head", "move", "proceed", "continue",
                       "make your way", "travel", "keep walking", "carry on"});
  }
  std::string Forward() {
    return Pick(rng_, {"straight", "forward", "straight ahead", "ahead", "straight forward",
                       "straight on", "forward a bit", "onward"});
  }
  std::string Side(int side) {
    const std::string s = side > 0 ? "left" : "right";
    return Pick(rng_, {"on your ", "on your ", "on the ", "to your ", "at your "}) + s +
           Pick(rng_, {"", "", "", " side", " hand side"});
  }
  std::string Door() {
    return Pick(rng_, {"doorway", "doorway", "door", "entrance", "opening", "entryway", "doorframe",
                       "open door"});
  }

  std::string TurnWords(TurnKind k) {
    const bool left = k == TurnKind::kLeft || k == TurnKind::kSlightLeft;
    const std::string d = left ? "left" : "right";
    switch (k) {
      case TurnKind::kSlightLeft:
      case TurnKind::kSlightRight:
        return Pick(rng_, {"bear ", "veer ", "turn slightly ", "go slightly ", "curve "}) + d;
      case TurnKind::kLeft:
      case TurnKind::kRight:
        return Pick(rng_, {"turn ", "turn ", "turn ", "make a ", "take a ", "hang a ", "go "}) + d;
      case TurnKind::kAround:
        return Pick(rng_,
                    {"turn around", "turn around", "make a u-turn", "turn all the way around"});
      case TurnKind::kStraight:
        break;
    }
    return Walk() + " " + Forward();
  }

 private:
  const SceneSemantics& sem_;
  Rng& rng_;
};

const char* Direction(TurnKind k) {
  switch (k) {
    case TurnKind::kSlightLeft:
    case TurnKind::kLeft:
      return "left";
    case TurnKind::kSlightRight:
    case TurnKind::kRight:
      return "right";
    case TurnKind::kAround:
      return "around";
    case TurnKind::kStraight:
      break;
  }
  return "";
}

// One step of the plan, realised at a detail level 0..2.
struct Step {
  enum class Kind { kStart, kTransition, kThrough, kPass, kTurn, kStop } kind;
  int vertex = 0;
  TurnKind turn = TurnKind::kStraight;
  int room_from = -1, room_to = -1;
  int object = -1;         // kPass / kStop; kTurn: a landmark at the turn (-1: none)
  int side = 0;            // kPass
  int second = -1;         // kPass: a landmark on the other side ("between")
  int next_landmark = -1;  // kPass: the next landmark passed, named in the same phrase
  float distance_m = 0;    // kTurn: length of the leg after the turn
  // kStop without a landmark: where in the room the goal is (RoomPart: 1 middle, 2 corner).
  int room_part = 0;
  bool optional = false;
  int detail = 1;
};

struct Realised {
  std::string text;
  std::vector<int> rooms, objects;
  std::vector<NamedTurn> turns;
  std::vector<NamedSide> sides;
  int stop_object = -1;
};

class Realiser {
 public:
  Realiser(const SceneSemantics& sem, Rng& rng) : sem_(sem), rng_(rng), p_(sem, rng) {}

  Realised Say(const Step& s) {
    Realised r;
    switch (s.kind) {
      case Step::Kind::kStart:
        Start(s, r);
        break;
      case Step::Kind::kTransition:
        Transition(s, r);
        break;
      case Step::Kind::kThrough:
        Through(s, r);
        break;
      case Step::Kind::kPass:
        Pass(s, r);
        break;
      case Step::Kind::kTurn:
        Turn(s, r);
        break;
      case Step::Kind::kStop:
        Stop(s, r);
        break;
    }
    return r;
  }

 private:
  void NameTurn(const Step& s, Realised& r) {
    if (s.turn != TurnKind::kStraight) r.turns.push_back({s.vertex, Direction(s.turn)});
  }
  std::string Room(int id, Realised& r) {
    r.rooms.push_back(id);
    return p_.RoomName(id);
  }
  std::string Object(int id, int detail, Realised& r) {
    r.objects.push_back(id);
    return p_.Object(id, detail);
  }

  void Start(const Step& s, Realised& r) {
    if (s.turn == TurnKind::kStraight) {
      r.text = s.detail == 0 ? p_.Walk() + " " + p_.Forward()
                             : Pick(rng_, {"walk", "go", "head", "move"}) + " " +
                                   Pick(rng_, {"straight ahead", "forward a few steps",
                                               "straight forward", "forward"});
      return;
    }
    NameTurn(s, r);
    r.text = p_.TurnWords(s.turn);
    if (s.detail > 1 && s.turn != TurnKind::kAround) {
      r.text += Pick(rng_, {" and walk forward", " and go straight", " and head forward"});
    } else if (s.detail > 1) {
      r.text += Pick(rng_, {" so you are facing the other way", " and walk straight"});
    }
  }

  void Transition(const Step& s, Realised& r) {
    const bool same_type = sem_.rooms[static_cast<size_t>(s.room_from)].type ==
                           sem_.rooms[static_cast<size_t>(s.room_to)].type;
    if (same_type) {
      r.text = Pick(rng_, {"go into", "walk into", "continue into", "enter"}) + " " +
               Pick(rng_, {"the next ", "another ", "the other ", "the second "}) +
               Room(s.room_to, r);
      return;
    }
    const std::string door = p_.Door();
    switch (s.detail == 0 ? rng_.UniformInt(2) : 2 + rng_.UniformInt(s.detail > 1 ? 5 : 3)) {
      case 0:
        r.text = Pick(rng_, {"enter", "go into", "walk into", "step into", "head into"}) + " the " +
                 Room(s.room_to, r);
        return;
      case 1:
        r.text = Pick(rng_, {"exit", "leave"}) + " the " + Room(s.room_from, r);
        return;
      case 2:
        r.text = Pick(rng_, {"go through", "walk through", "pass through", "step through"}) +
                 " the " + door + " into the " + Room(s.room_to, r);
        return;
      case 3:
        r.text = Pick(rng_, {"exit", "leave", "walk out of"}) + " the " + Room(s.room_from, r) +
                 " and " + Pick(rng_, {"enter", "go into", "walk into"}) + " the " +
                 Room(s.room_to, r);
        return;
      case 4:
        r.text = p_.Walk() + " " + Pick(rng_, {"into", "toward", "towards", "to"}) + " the " +
                 Room(s.room_to, r);
        return;
      case 5:
        r.text = p_.Walk() + " out of the " + Room(s.room_from, r) + " through the " + door +
                 " and into the " + Room(s.room_to, r);
        return;
      default:
        r.text = Pick(rng_, {"exit", "leave"}) + " the " + Room(s.room_from, r) + " through the " +
                 door + " and " + Pick(rng_, {"step", "walk", "go"}) + " into the " +
                 Room(s.room_to, r);
        return;
    }
  }

  void Through(const Step& s, Realised& r) {
    const std::string& type = sem_.rooms[static_cast<size_t>(s.room_to)].type;
    if (type == "hallway" && Chance(rng_, 0.6)) {
      r.text = p_.Walk() + " " + Pick(rng_, {"down", "along", "through", "up"}) + " the " +
               Room(s.room_to, r);
      if (s.detail > 1) r.text += Pick(rng_, {" a few steps", " a little", " a bit"});
      return;
    }
    r.text = p_.Walk() + " " + Pick(rng_, {"through", "across", "straight through"}) + " the " +
             Room(s.room_to, r);
  }

  void Pass(const Step& s, Realised& r) {
    const std::string o = Object(s.object, s.detail, r);
    if (s.second >= 0 && s.detail > 0) {
      r.text = p_.Walk() + " between " + o + " and " + Object(s.second, s.detail - 1, r);
      return;
    }
    const bool say_side = s.side != 0 && s.detail > 0 && Chance(rng_, s.detail > 1 ? 0.8 : 0.5);
    std::string side;
    if (say_side) {
      side = " " + p_.Side(s.side);
      r.sides.push_back({s.object, s.side > 0 ? "left" : "right"});
    }
    if (s.next_landmark >= 0 && s.detail > 0) {  // two landmarks in one phrase
      r.text = Pick(rng_, {"walk past", "go past", "pass", "continue past"}) + " " + o + side +
               " and " + Object(s.next_landmark, s.detail - 1, r);
      return;
    }
    switch (rng_.UniformInt(say_side ? 6 : 4)) {
      case 0:
        r.text = p_.Walk() + " " + Pick(rng_, {"past", "past", "by", "beside", "alongside"}) + " " +
                 o + side;
        return;
      case 3:
        r.text = Pick(rng_, {"you will see ", "you will pass ", "you should see "}) + o + side;
        return;
      case 4:
        r.text =
            Pick(rng_, {"with ", "keeping "}) + o + side + ", " + p_.Walk() + " " + p_.Forward();
        return;
      case 1:
        r.text = Pick(rng_, {"pass", "go past", "walk by", "move past", "continue past"}) + " " +
                 o + side;
        return;
      case 2:
        r.text = p_.Walk() + " " + Pick(rng_, {"toward", "towards"}) + " " + o + side;
        return;
      default:
        r.text = "keep " + o + side;
        return;
    }
  }

  void Turn(const Step& s, Realised& r) {
    NameTurn(s, r);
    r.text = p_.TurnWords(s.turn);
    if (s.object >= 0 && s.detail > 0) {
      r.text += " " + Pick(rng_, {"at", "at", "by", "near", "after"}) + " " +
                Object(s.object, s.detail - 1, r);
    }
    if (s.detail > 1 && s.turn != TurnKind::kAround) {
      r.text += s.distance_m >= 1.5f
                    ? Pick(rng_, {" and walk about ", " and go roughly ", " and continue about ",
                                  " and walk approximately "}) +
                          Metres(s.distance_m)
                    : Pick(rng_, {" and keep going", " and walk straight", " and continue forward",
                                  " and go forward", " and take a few steps"});
    }
  }

  // "two meters", "three and a half meters": the distance rounded to half a metre.
  static std::string Metres(float m) {
    static const char* kNumbers[] = {"zero",  "one",   "two",  "three", "four",   "five",  "six",
                                     "seven", "eight", "nine", "ten",   "eleven", "twelve"};
    const int halves = std::clamp(static_cast<int>(std::lround(m * 2)), 2, 24);
    std::string t = kNumbers[halves / 2];
    if (halves % 2) t += " and a half";
    return t + (halves == 2 ? " meter" : " meters");
  }

  void Stop(const Step& s, Realised& r) {
    const std::string verb = Pick(rng_, {"stop", "stop", "stop", "wait", "wait", "stand", "halt",
                                         "pause", "stay", "come to a stop", "remain"});
    if (s.object >= 0) {
      r.stop_object = s.object;
      const std::string o = Object(s.object, s.detail, r);
      switch (rng_.UniformInt(s.detail > 0 ? 4 : 2)) {
        case 0:
          r.text = verb + " " +
                   Pick(rng_, {"next to", "by", "near", "beside", "in front of", "close to"}) +
                   " " + o;
          return;
        case 1:
          r.text = verb + " " +
                   Pick(rng_, {"when you reach", "once you get to", "when you get to",
                               "once you reach"}) +
                   " " + o;
          return;
        case 2:
          r.text = verb + " " + Pick(rng_, {"just ", "directly ", ""}) +
                   Pick(rng_, {"next to", "in front of", "beside"}) + " " + o + " and " +
                   Pick(rng_, {"wait there", "wait", "you are done", "that is your goal"});
          return;
        default:
          r.text = Pick(rng_, {"your goal is", "you will stop", "the goal is"}) + " " +
                   Pick(rng_, {"next to", "near", "by"}) + " " + o;
          return;
      }
    }
    if (s.room_to >= 0) {
      const std::string part =
          s.room_part == 1   ? Pick(rng_, {"in the middle of the ", "in the center of the "})
          : s.room_part == 2 ? Pick(rng_, {"in the corner of the ", "in a corner of the "})
                             : Pick(rng_, {"in the ", "inside the ", "once you are in the ",
                                           "as soon as you enter the ", "just inside the "});
      r.text = verb + " " + part + Room(s.room_to, r);
      return;
    }
    r.text = Pick(rng_, {"stop there", "wait there", "and stop", "stop"});
  }

  const SceneSemantics& sem_;
  Rng& rng_;
  Phrases p_;
};

// 1 when p lies in the middle fifth (per axis) of the room, 2 within 1 m of two of its walls
// (a corner), else 0.
int RoomPart(const Aabb& room, const Vec3f& p) {
  const float w = room.max.x() - room.min.x(), d = room.max.z() - room.min.z();
  const float fx = (p.x() - room.min.x()) / w, fz = (p.z() - room.min.z()) / d;
  if (std::abs(fx - 0.5f) < 0.1f && std::abs(fz - 0.5f) < 0.1f) return 1;
  const bool near_x = p.x() - room.min.x() < 1.0f || room.max.x() - p.x() < 1.0f;
  const bool near_z = p.z() - room.min.z() < 1.0f || room.max.z() - p.z() < 1.0f;
  return near_x && near_z ? 2 : 0;
}

// The plan: steps in path order. Landmarks near a turn anchor it; two landmarks on opposite
// sides at nearly the same place become "between".
std::vector<Step> Plan(const SceneSemantics& sem, const PathDescription& path, Rng& rng) {
  std::vector<Step> out;
  const auto& ev = path.events;
  std::set<int> used_objects;
  for (size_t i = 0; i < ev.size(); ++i) {
    const PathEvent& e = ev[i];
    Step s{};
    s.vertex = e.vertex;
    switch (e.kind) {
      case PathEvent::Kind::kStartTurn:
        s.kind = Step::Kind::kStart;
        s.turn = e.turn;
        s.optional = e.turn == TurnKind::kStraight;
        out.push_back(s);
        break;
      case PathEvent::Kind::kLeaveRoom: {
        if (i + 1 >= ev.size() || ev[i + 1].kind != PathEvent::Kind::kEnterRoom) break;
        s.kind = Step::Kind::kTransition;
        s.room_from = e.room_id;
        s.room_to = ev[++i].room_id;
        // Entered and left again without a turn: "walk through the hall".
        size_t j = i + 1;
        bool turn_between = false;
        for (; j < ev.size() && ev[j].kind != PathEvent::Kind::kLeaveRoom; ++j) {
          turn_between |= ev[j].kind == PathEvent::Kind::kTurn;
        }
        if (j < ev.size() && !turn_between && j + 1 < ev.size() && Chance(rng, 0.5)) {
          s.kind = Step::Kind::kThrough;
        }
        // Rooms on the way may go unnamed (R2R often names only some); the last one is kept.
        s.optional = j < ev.size();
        out.push_back(s);
        break;
      }
      case PathEvent::Kind::kPassObject: {
        if (used_objects.count(e.object) || !Chance(rng, 0.8)) break;
        s.kind = Step::Kind::kPass;
        s.object = e.object;
        s.side = e.side;
        s.optional = true;
        used_objects.insert(e.object);
        if (i + 1 < ev.size() && ev[i + 1].kind == PathEvent::Kind::kPassObject &&
            ev[i + 1].vertex == e.vertex && e.side != 0 && ev[i + 1].side == -e.side &&
            Chance(rng, 0.5)) {
          s.second = ev[++i].object;
          used_objects.insert(s.second);
        } else if (i + 1 < ev.size() && ev[i + 1].kind == PathEvent::Kind::kPassObject &&
                   !used_objects.count(ev[i + 1].object) && Chance(rng, 0.35)) {
          s.next_landmark = ev[++i].object;
          used_objects.insert(s.next_landmark);
        }
        out.push_back(s);
        break;
      }
      case PathEvent::Kind::kTurn:
        s.kind = Step::Kind::kTurn;
        s.turn = e.turn;
        if (e.vertex + 1 < static_cast<int>(path.points.size())) {
          const Vec3f d = path.points[static_cast<size_t>(e.vertex) + 1] -
                          path.points[static_cast<size_t>(e.vertex)];
          s.distance_m = std::hypot(d.x(), d.z());
        }
        s.optional = e.turn == TurnKind::kSlightLeft || e.turn == TurnKind::kSlightRight;
        // A landmark passed on the segment that ends at this turn anchors it.
        if (!out.empty() && out.back().kind == Step::Kind::kPass && out.back().second < 0 &&
            out.back().vertex == e.vertex - 1 && Chance(rng, 0.5)) {
          s.object = out.back().object;
          out.pop_back();
        }
        out.push_back(s);
        break;
      case PathEvent::Kind::kStop:
        s.kind = Step::Kind::kStop;
        s.object = e.object;
        s.room_to = e.room_id;
        if (e.object < 0 && e.room_id >= 0 && !path.points.empty()) {
          s.room_part =
              RoomPart(sem.rooms[static_cast<size_t>(e.room_id)].bounds, path.points.back());
        }
        out.push_back(s);
        break;
      case PathEvent::Kind::kEnterRoom:
        break;
    }
  }
  return out;
}

// Target length: log-normal with the configured mean and sd, clamped.
int TargetWords(const InstructionConfig& cfg, Rng& rng) {
  const double m = cfg.r2r_mean_words, sd = cfg.r2r_sd_words;
  const double sigma2 = std::log(1.0 + (sd * sd) / (m * m));
  const double mu = std::log(m) - sigma2 / 2;
  const double words = std::exp(mu + std::sqrt(sigma2) * rng.Normal());
  return std::clamp(static_cast<int>(std::lround(words)), cfg.min_words, cfg.r2r_max_words);
}

// Sentence joining: 1-3 steps per sentence, R2R's connectives, optional sentence openers.
struct Joined {
  std::string text;
  int words = 0;
};

Joined Join(const std::vector<std::string>& parts, Rng& rng) {
  std::string text;
  int in_sentence = 0;
  for (size_t i = 0; i < parts.size(); ++i) {
    const bool last = i + 1 == parts.size();
    std::string part = parts[i];
    if (i > 0) {
      const bool new_sentence = in_sentence >= 3 || (in_sentence >= 1 && Chance(rng, 0.4));
      if (new_sentence) {
        text += ". ";
        in_sentence = 0;
        if (Chance(rng, 0.3)) {
          part = Pick(rng, {"then ", "next ", "after that ", "now ", "from there ", "once there ",
                            "afterwards ", "at that point ", "from here ", "when you get there ",
                            "once you are there "}) +
                 part;
        }
      } else if (last) {
        text += Pick(rng, {" and ", ", then ", " and then ", " then ", ". finally ", ". lastly "});
      } else {
        text += Pick(rng, {" and ", " and ", ", ", ", then ", " then "});
      }
    }
    if (part.rfind("and ", 0) == 0 && i == 0) part = part.substr(4);
    text += part;
    ++in_sentence;
  }
  Joined j{text + ".", 0};
  j.words = CountWords(j.text);
  return j;
}

struct Draft {
  std::vector<Step> steps;
  std::vector<Realised> said;
  Joined joined;
};

Draft Realise(const SceneSemantics& sem, std::vector<Step> steps, Rng& rng) {
  Draft d;
  Realiser r(sem, rng);
  std::vector<std::string> parts;
  for (const Step& s : steps) {
    d.said.push_back(r.Say(s));
    parts.push_back(d.said.back().text);
  }
  d.steps = std::move(steps);
  d.joined = Join(parts, rng);
  return d;
}

// Fits the plan to `target` words: drop optional steps (from the middle outward) or lower the
// detail of steps while too long; raise the detail while too short.
std::vector<Step> FitPlan(std::vector<Step> steps, int target, const SceneSemantics& sem,
                          Rng& rng) {
  auto estimate = [&](const std::vector<Step>& s) {
    Rng probe(rng.NextU64());
    return Realise(sem, s, probe).joined.words;
  };
  int words = estimate(steps);
  for (int guard = 0; guard < 40 && words != target; ++guard) {
    std::vector<size_t> can;
    if (words > target) {
      for (size_t i = 0; i < steps.size(); ++i) {
        if (steps[i].detail > 0) can.push_back(i);
      }
      const bool drop = can.empty() || Chance(rng, 0.5);
      if (drop) {
        std::vector<size_t> optional;
        for (size_t i = 0; i < steps.size(); ++i) {
          if (steps[i].optional) optional.push_back(i);
        }
        if (optional.empty() && can.empty()) break;
        if (!optional.empty()) {
          steps.erase(steps.begin() + static_cast<long>(optional[rng.UniformInt(optional.size())]));
          words = estimate(steps);
          continue;
        }
      }
      steps[can[rng.UniformInt(can.size())]].detail -= 1;
    } else {
      for (size_t i = 0; i < steps.size(); ++i) {
        if (steps[i].detail < 2) can.push_back(i);
      }
      if (can.empty()) break;
      steps[can[rng.UniformInt(can.size())]].detail += 1;
    }
    const int next = estimate(steps);
    if (words < target && next > target + 4) break;  // overshoot: keep the shorter one
    words = next;
  }
  return steps;
}

}  // namespace

const std::vector<std::string>& R2rNames(const std::string& canonical) {
  static const std::vector<std::string> kNone;
  const auto it = NameTable().find(canonical);
  return it == NameTable().end() ? kNone : it->second;
}

std::vector<GeneratedInstruction> GenerateR2rInstructions(const SceneSemantics& sem,
                                                          const PathDescription& path, int count,
                                                          Rng& rng, const InstructionConfig& cfg) {
  std::vector<GeneratedInstruction> out;
  std::set<std::string> seen;
  for (int attempt = 0; static_cast<int>(out.size()) < count && attempt < 20 * count; ++attempt) {
    const int target = TargetWords(cfg, rng);
    const std::vector<Step> steps = FitPlan(Plan(sem, path, rng), target, sem, rng);
    Draft d = Realise(sem, steps, rng);
    if (d.joined.words < cfg.min_words || !seen.insert(d.joined.text).second) continue;
    GeneratedInstruction g;
    g.text = d.joined.text;
    for (const Realised& r : d.said) {
      g.rooms_named.insert(g.rooms_named.end(), r.rooms.begin(), r.rooms.end());
      g.objects_named.insert(g.objects_named.end(), r.objects.begin(), r.objects.end());
      g.turns_named.insert(g.turns_named.end(), r.turns.begin(), r.turns.end());
      g.sides_named.insert(g.sides_named.end(), r.sides.begin(), r.sides.end());
      if (r.stop_object >= 0) g.stop_object = r.stop_object;
    }
    g.SortNamed();
    out.push_back(std::move(g));
  }
  return out;
}

}  // namespace safevln
