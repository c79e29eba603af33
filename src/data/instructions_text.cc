// Instruction text from a PathDescription: clauses with synonyms, three styles (rooms first,
// landmarks first, mixed), joined into R2R-like sentences within the word limits.
#include <algorithm>
#include <set>
#include <utility>

#include "safevln/core/check.h"
#include "safevln/data/instructions.h"

namespace safevln {
namespace {

using Choices = std::vector<const char*>;

const char* Pick(Rng& rng, const Choices& w) { return w[rng.UniformInt(w.size())]; }

struct Clause {
  Clause(std::string t, int p, std::vector<int> r = {}, std::vector<int> o = {})
      : text(std::move(t)), priority(p), rooms(std::move(r)), objects(std::move(o)) {}
  std::string text;
  int priority = 0;  // lower is dropped first when the text is too long
  std::vector<int> rooms;
  std::vector<int> objects;
};

class ClauseMaker {
 public:
  ClauseMaker(const SceneSemantics& sem, Rng& rng) : sem_(sem), rng_(rng) {}

  std::string Room(int id) {
    const std::string& type = sem_.rooms[static_cast<size_t>(id)].type;
    if (type == "living room") return Pick(rng_, {"living room", "living room", "lounge"});
    if (type == "office") return Pick(rng_, {"office", "study"});
    if (type == "hallway") return Pick(rng_, {"hallway", "hallway", "hall", "corridor"});
    if (type == "bathroom") return Pick(rng_, {"bathroom", "bathroom", "washroom"});
    if (type == "laundry") return "laundry room";
    return type;
  }
  std::string Object(int id) {
    const std::string& c = sem_.objects[static_cast<size_t>(id)].class_name;
    if (c == "sofa") return Pick(rng_, {"sofa", "couch"});
    if (c == "tv stand") return Pick(rng_, {"tv stand", "television stand"});
    return c;
  }
  std::string Walk() { return Pick(rng_, {"walk", "go", "head", "proceed", "move"}); }

  std::string Turn(TurnKind k) {
    switch (k) {
      case TurnKind::kSlightLeft:
        return Pick(rng_, {"bear left", "veer left", "turn slightly left", "go slightly left"});
      case TurnKind::kSlightRight:
        return Pick(rng_, {"bear right", "veer right", "turn slightly right", "go slightly right"});
      case TurnKind::kLeft:
        return Pick(rng_, {"turn left", "make a left", "take a left", "turn to your left"});
      case TurnKind::kRight:
        return Pick(rng_, {"turn right", "make a right", "take a right", "turn to your right"});
      case TurnKind::kAround:
        return Pick(rng_, {"turn around", "turn around", "make a u-turn"});
      case TurnKind::kStraight:
        break;
    }
    return Walk() + " " + Pick(rng_, {"straight", "forward", "straight ahead"});
  }

  Clause Start(TurnKind k) {
    if (k == TurnKind::kStraight)
      return {Walk() + " " + Pick(rng_, {"forward", "straight ahead"}), 1};
    return {Turn(k), 2};
  }
  Clause Leave(int room) {
    const std::string r = Room(room);
    std::string t = rng_.Bernoulli(0.5) ? std::string(Pick(rng_, {"exit", "leave"})) + " the " + r
                                        : Walk() + " out of the " + r;
    return {t, 3, {room}, {}};
  }
  Clause Enter(int room) {
    return {std::string(Pick(rng_, {"enter", "go into", "walk into", "head into", "step into"})) +
                " the " + Room(room),
            3,
            {room},
            {}};
  }
  // Into a room of the same type as the one left: "go into the next bedroom".
  Clause EnterAnother(int from, int to) {
    return {std::string(Pick(rng_, {"enter", "go into", "walk into", "continue into"})) + " " +
                Pick(rng_, {"the next", "another", "the other"}) + " " + Room(to),
            3,
            {from, to},
            {}};
  }
  Clause LeaveInto(int from, int to) {
    const std::string a = Room(from), b = Room(to);
    switch (rng_.UniformInt(3)) {
      case 0:
        return {std::string(Pick(rng_, {"exit", "leave"})) + " the " + a + " into the " + b,
                3,
                {from, to},
                {}};
      case 1:
        return {Walk() + " out of the " + a + " and into the " + b, 3, {from, to}, {}};
      default:
        return {Walk() + " from the " + a + " into the " + b, 3, {from, to}, {}};
    }
  }
  Clause Through(int room) {
    return {Walk() + " " + Pick(rng_, {"through", "across"}) + " the " + Room(room), 3, {room}, {}};
  }
  Clause Pass(int object) {
    const std::string o = Object(object);
    std::string t = rng_.Bernoulli(0.5)
                        ? Walk() + " past the " + o
                        : std::string(Pick(rng_, {"pass the ", "go by the ", "walk by the "})) + o;
    return {t, 1, {}, {object}};
  }
  Clause Stop(const PathEvent& e) {
    if (e.object >= 0) {
      if (rng_.Bernoulli(0.2)) {
        return {std::string(Pick(rng_, {"stop when you reach the ", "wait once you get to the "})) +
                    Object(e.object),
                9,
                {},
                {e.object}};
      }
      return {std::string(Pick(rng_, {"stop", "wait", "stand", "stop"})) + " " +
                  Pick(rng_, {"next to", "by", "near", "beside", "in front of"}) + " the " +
                  Object(e.object),
              9,
              {},
              {e.object}};
    }
    if (e.room_id >= 0) {
      return {std::string(Pick(rng_, {"stop", "wait"})) + " " +
                  Pick(rng_, {"in the", "inside the", "once you are in the"}) + " " +
                  Room(e.room_id),
              9,
              {e.room_id},
              {}};
    }
    return {Pick(rng_, {"stop there", "wait there", "stop in the doorway"}), 9};
  }

 private:
  const SceneSemantics& sem_;
  Rng& rng_;
};

// Clauses of one style: 0 rooms first, 1 landmarks first, 2 mixed.
std::vector<Clause> MakeClauses(const SceneSemantics& sem, const PathDescription& path, int style,
                                Rng& rng) {
  ClauseMaker m(sem, rng);
  std::vector<Clause> out;
  const auto& ev = path.events;
  int through_room = -1;
  for (size_t i = 0; i < ev.size(); ++i) {
    const PathEvent& e = ev[i];
    switch (e.kind) {
      case PathEvent::Kind::kStartTurn:
        out.push_back(m.Start(e.turn));
        break;
      case PathEvent::Kind::kLeaveRoom: {
        if (i + 1 >= ev.size() || ev[i + 1].kind != PathEvent::Kind::kEnterRoom) break;
        const int from = e.room_id, to = ev[++i].room_id;
        if (through_room == from) {  // already said "walk through the <from>"
          out.push_back(m.Enter(to));
          through_room = -1;
          break;
        }
        if (sem.rooms[static_cast<size_t>(from)].type == sem.rooms[static_cast<size_t>(to)].type) {
          out.push_back(m.EnterAnother(from, to));
          break;
        }
        // Entered and left again without a turn in between: "walk through the hall".
        size_t j = i + 1;
        bool turn_between = false;
        for (; j < ev.size() && ev[j].kind != PathEvent::Kind::kLeaveRoom; ++j) {
          turn_between |= ev[j].kind == PathEvent::Kind::kTurn;
        }
        if (j < ev.size() && ev[j].room_id == to && !turn_between && rng.Bernoulli(0.6)) {
          if (rng.Bernoulli(0.5)) out.push_back(m.Leave(from));
          out.push_back(m.Through(to));
          through_room = to;
        } else if (style == 1 || rng.Bernoulli(0.4)) {
          out.push_back(rng.Bernoulli(0.7) ? m.Enter(to) : m.Leave(from));
        } else {
          out.push_back(m.LeaveInto(from, to));
        }
        break;
      }
      case PathEvent::Kind::kEnterRoom:
        break;
      case PathEvent::Kind::kPassObject: {
        const double keep = style == 0 ? 0.25 : style == 1 ? 0.9 : 0.5;
        if (rng.Bernoulli(keep)) out.push_back(m.Pass(e.object));
        break;
      }
      case PathEvent::Kind::kTurn: {
        const bool slight = e.turn == TurnKind::kSlightLeft || e.turn == TurnKind::kSlightRight;
        if (!(slight && style == 0 && rng.Bernoulli(0.6))) {
          Clause c{m.Turn(e.turn), slight ? 1 : 2};
          out.push_back(c);
        }
        break;
      }
      case PathEvent::Kind::kStop:
        out.push_back(m.Stop(e));
        break;
    }
  }
  return out;
}

std::string Join(const std::vector<Clause>& clauses, Rng& rng) {
  std::string text;
  int in_sentence = 0;
  for (size_t i = 0; i < clauses.size(); ++i) {
    const bool last = i + 1 == clauses.size();
    if (i > 0) {
      const bool new_sentence = in_sentence >= 2 || (in_sentence == 1 && rng.Bernoulli(0.35));
      if (new_sentence) {
        text += ". ";
        in_sentence = 0;
      } else if (last) {
        text += rng.Bernoulli(0.5) ? " and " : ", then ";
      } else {
        text += rng.Bernoulli(0.6) ? " and " : ", ";
      }
    }
    text += clauses[i].text;
    ++in_sentence;
  }
  return text + ".";
}

int Words(const std::vector<Clause>& clauses) {
  int n = 0;
  for (const Clause& c : clauses) n += CountWords(c.text) + 1;  // + a connector
  return n;
}

// Drops the lowest-priority clauses (latest first) until the text fits.
void Shorten(std::vector<Clause>& clauses, int max_words) {
  while (Words(clauses) > max_words && clauses.size() > 1) {
    size_t drop = 0;
    for (size_t i = 0; i < clauses.size(); ++i) {
      if (clauses[i].priority <= clauses[drop].priority) drop = i;
    }
    if (clauses[drop].priority >= 9) break;
    clauses.erase(clauses.begin() + static_cast<long>(drop));
  }
}

// Pads a short text with landmarks not named yet, then with route-neutral phrases.
void Lengthen(std::vector<Clause>& clauses, const SceneSemantics& sem, const PathDescription& path,
              int min_words, Rng& rng) {
  ClauseMaker m(sem, rng);
  for (const PathEvent& e : path.events) {
    if (Words(clauses) >= min_words + 1) return;
    if (e.kind != PathEvent::Kind::kPassObject) continue;
    const bool named = std::any_of(clauses.begin(), clauses.end(), [&](const Clause& c) {
      return std::find(c.objects.begin(), c.objects.end(), e.object) != c.objects.end();
    });
    if (!named) clauses.insert(clauses.end() - 1, m.Pass(e.object));
  }
  const std::vector<std::string> fillers = {"keep going straight", "continue forward a few steps",
                                            "follow the path ahead", "keep walking"};
  for (size_t k = 0; Words(clauses) < min_words + 1 && k < 4; ++k) {
    clauses.insert(clauses.end() - 1, Clause{fillers[(k + rng.UniformInt(4)) % 4], 0});
  }
}

}  // namespace

void GeneratedInstruction::SortNamed() {
  for (auto* v : {&rooms_named, &objects_named}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
}

std::vector<GeneratedInstruction> GenerateInstructions(const SceneSemantics& sem,
                                                       const PathDescription& path, int count,
                                                       Rng& rng, const InstructionConfig& cfg) {
  cfg.Validate();
  if (cfg.language == InstructionLanguage::kR2r) {
    return GenerateR2rInstructions(sem, path, count, rng, cfg);
  }
  std::vector<GeneratedInstruction> out;
  std::set<std::string> seen;
  for (int attempt = 0; static_cast<int>(out.size()) < count && attempt < 30 * count; ++attempt) {
    std::vector<Clause> clauses = MakeClauses(sem, path, attempt % 3, rng);
    Lengthen(clauses, sem, path, cfg.min_words, rng);
    Shorten(clauses, cfg.max_words);
    GeneratedInstruction g;
    g.text = Join(clauses, rng);
    const int words = CountWords(g.text);
    if (words < cfg.min_words || words > cfg.max_words || !seen.insert(g.text).second) continue;
    for (const Clause& c : clauses) {
      g.rooms_named.insert(g.rooms_named.end(), c.rooms.begin(), c.rooms.end());
      g.objects_named.insert(g.objects_named.end(), c.objects.begin(), c.objects.end());
    }
    g.SortNamed();
    out.push_back(std::move(g));
  }
  return out;
}

}  // namespace safevln
