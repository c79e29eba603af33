#include "furniture.h"

#include <algorithm>
#include <map>

#include "safevln/scene/house_generator.h"

namespace safevln::furniture {
namespace {

float U(Rng& rng, float lo, float hi) { return static_cast<float>(rng.Uniform(lo, hi)); }

Part BoxPart(float x0, float y0, float z0, float x1, float y1, float z1, int slot = 0) {
  return Part{false, Vec3f(x0, y0, z0), Vec3f(x1, y1, z1), slot};
}
Part CylPart(float cx, float cz, float r, float y0, float y1, int slot = 0) {
  return Part{true, Vec3f(cx - r, y0, cz - r), Vec3f(cx + r, y1, cz + r), slot};
}

// A block filling the footprint: half sizes w/2, d/2, from y0 to y1.
Part Block(float w, float d, float y0, float y1, int slot = 0) {
  return BoxPart(-w / 2, y0, -d / 2, w / 2, y1, d / 2, slot);
}

// Four thin legs under a top at height h.
void AddLegs(std::vector<Part>& parts, float w, float d, float h, float leg) {
  for (int sx : {-1, 1}) {
    for (int sz : {-1, 1}) {
      const float cx = sx * (w / 2 - leg), cz = sz * (d / 2 - leg);
      parts.push_back(BoxPart(cx - leg / 2, 0, cz - leg / 2, cx + leg / 2, h, cz + leg / 2, 1));
    }
  }
}

Item Table(const std::string& name, float w, float d, float h, Placement pl) {
  Item it{name, pl, w, d, {}, {}};
  it.parts.push_back(Block(w, d, h - 0.03f, h));
  AddLegs(it.parts, w, d, h - 0.03f, 0.04f);
  return it;
}

Item Chair(const std::string& name, float seat, float back_h, bool pole) {
  Item it{name, Placement::kFree, seat, seat, {}, {}};
  it.parts.push_back(Block(seat, seat, 0.42f, 0.47f));
  it.parts.push_back(BoxPart(-seat / 2, 0.47f, -seat / 2, seat / 2, back_h, -seat / 2 + 0.05f));
  if (pole) {
    it.parts.push_back(CylPart(0, 0, 0.03f, 0.0f, 0.42f, 1));
    it.parts.push_back(CylPart(0, 0, 0.28f, 0.0f, 0.05f, 1));
  } else {
    AddLegs(it.parts, seat, seat, 0.42f, 0.03f);
  }
  return it;
}

// The landmark classes R2R's instructions lean on beyond furniture (paintings, mirrors,
// fireplaces, stairs, ...): HouseConfig::Landmarks::kRich adds them.
// Landmarks whose shape is one box or cylinder: footprint w x d (m), from y0 to y1 above the
// floor.
struct SimpleDecor {
  const char* name;
  Placement placement;
  float w, d, y0, y1;
  bool cylinder;
};

const SimpleDecor* FindSimpleDecor(const std::string& c) {
  constexpr Placement kWall = Placement::kAgainstWall, kFree = Placement::kFree,
                      kMounted = Placement::kWallMounted;
  static const SimpleDecor kDecor[] = {
      {"window", kMounted, 1.2f, 0.03f, 0.9f, 2.0f, false},
      {"curtains", kMounted, 1.4f, 0.06f, 0.3f, 2.3f, false},
      {"microwave", kMounted, 0.5f, 0.4f, 1.4f, 1.7f, false},
      {"globe", kFree, 0.4f, 0.4f, 0.0f, 1.0f, true},
      {"basket", kWall, 0.4f, 0.4f, 0.0f, 0.35f, true},
      {"laundry basket", kWall, 0.5f, 0.5f, 0.0f, 0.55f, true},
      {"stool", kFree, 0.36f, 0.36f, 0.0f, 0.65f, true},
      {"rocking chair", kFree, 0.6f, 0.8f, 0.0f, 1.0f, false},
      {"bean bag", kFree, 0.8f, 0.8f, 0.0f, 0.5f, true},
      {"guitar", kWall, 0.4f, 0.15f, 0.0f, 1.0f, false},
      {"speaker", kWall, 0.3f, 0.3f, 0.0f, 1.0f, false},
      {"treadmill", kWall, 0.8f, 1.8f, 0.0f, 1.3f, false},
      {"exercise bike", kFree, 0.6f, 1.1f, 0.0f, 1.2f, false},
      {"ironing board", kWall, 1.2f, 0.35f, 0.0f, 0.9f, false},
      {"dishwasher", kWall, 0.6f, 0.6f, 0.0f, 0.85f, false},
      {"water cooler", kWall, 0.35f, 0.35f, 0.0f, 1.1f, false},
      {"fan", kFree, 0.5f, 0.5f, 0.0f, 1.2f, true},
      {"fire extinguisher", kWall, 0.2f, 0.2f, 0.0f, 0.6f, true},
      {"suitcase", kWall, 0.5f, 0.3f, 0.0f, 0.7f, false},
      {"boxes", kWall, 0.6f, 0.5f, 0.0f, 0.6f, false},
      {"crib", kWall, 1.3f, 0.7f, 0.0f, 1.0f, false},
      {"dog bed", kFree, 0.9f, 0.9f, 0.0f, 0.2f, true},
      {"hamper", kWall, 0.44f, 0.44f, 0.0f, 0.6f, true},
      {"wine rack", kWall, 0.8f, 0.35f, 0.0f, 1.2f, false},
      {"pillar", kFree, 0.4f, 0.4f, 0.0f, 2.6f, true},
      {"shower", kWall, 0.9f, 0.9f, 0.0f, 2.0f, false},
      {"bar", kWall, 1.6f, 0.6f, 0.0f, 1.05f, false},
      {"pool table", kFree, 2.2f, 1.2f, 0.0f, 0.8f, false},
      {"ping pong table", kFree, 2.7f, 1.5f, 0.0f, 0.76f, false},
      {"tree", kFree, 0.6f, 0.6f, 0.0f, 2.0f, true},
  };
  for (const SimpleDecor& d : kDecor) {
    if (c == d.name) return &d;
  }
  return nullptr;
}

bool BuildDecor(const std::string& c, Rng& rng, Item* out) {
  const Placement kWall = Placement::kAgainstWall, kFree = Placement::kFree,
                  kMounted = Placement::kWallMounted;
  if (const SimpleDecor* d = FindSimpleDecor(c)) {
    const Part part =
        d->cylinder ? CylPart(0, 0, d->w / 2, d->y0, d->y1) : Block(d->w, d->d, d->y0, d->y1);
    *out = Item{c, d->placement, d->w, d->d, {part}, {}};
    return true;
  }
  auto flat_on_wall = [&](float w, float y0, float y1, float depth) {
    *out = Item{c, kMounted, w, depth, {Block(w, depth, y0, y1)}, {}};
    return true;
  };
  if (c == "painting") {
    const float w = U(rng, 0.6f, 1.3f), y0 = U(rng, 1.1f, 1.4f);
    return flat_on_wall(w, y0, y0 + U(rng, 0.5f, 0.9f), 0.04f);
  }
  if (c == "mirror") {
    const float w = U(rng, 0.5f, 0.9f);
    return flat_on_wall(w, 1.0f, U(rng, 1.7f, 2.0f), 0.03f);
  }
  if (c == "television") {
    const float w = U(rng, 0.9f, 1.4f), y0 = U(rng, 1.0f, 1.2f);
    return flat_on_wall(w, y0, y0 + w * 0.56f, 0.06f);
  }
  if (c == "towel rack") return flat_on_wall(0.6f, 0.9f, 1.4f, 0.08f);
  if (c == "fireplace") {
    const float w = U(rng, 1.2f, 1.7f);
    *out = Item{c, kWall, w, 0.5f, {}, {}};
    out->parts.push_back(Block(w, 0.45f, 0.0f, 1.05f));
    out->parts.push_back(Block(w + 0.15f, 0.5f, 1.05f, 1.15f, 1));  // mantel
    return true;
  }
  if (c == "staircase") {
    // Steps rising along the wall to an upper floor that is not modelled; not walkable.
    const float w = U(rng, 2.4f, 3.0f), d = U(rng, 0.9f, 1.1f), top = 2.4f;
    constexpr int kSteps = 12;
    *out = Item{c, kWall, w, d, {}, {}};
    for (int i = 0; i < kSteps; ++i) {
      const float x0 = -w / 2 + w * i / kSteps, x1 = -w / 2 + w * (i + 1) / kSteps;
      out->parts.push_back(BoxPart(x0, 0, -d / 2, x1, top * (i + 1) / kSteps, d / 2, i % 2));
    }
    return true;
  }
  if (c == "vase") {
    const float r = U(rng, 0.12f, 0.18f);
    *out = Item{c, kWall, 2 * r, 2 * r, {CylPart(0, 0, r, 0, U(rng, 0.45f, 0.75f))}, {}};
    return true;
  }
  if (c == "trash can") {
    *out = Item{c, kWall, 0.32f, 0.32f, {CylPart(0, 0, 0.16f, 0, 0.5f)}, {}};
    return true;
  }
  if (c == "umbrella stand") {
    *out = Item{c, kWall, 0.26f, 0.26f, {CylPart(0, 0, 0.13f, 0, 0.6f)}, {}};
    return true;
  }
  if (c == "clock") {  // a standing clock
    *out = Item{c, kWall, 0.5f, 0.35f, {Block(0.5f, 0.35f, 0, U(rng, 1.8f, 2.05f))}, {}};
    return true;
  }
  if (c == "statue") {
    *out = Item{c, kFree, 0.45f, 0.45f, {}, {}};
    out->parts.push_back(Block(0.45f, 0.45f, 0, 0.3f, 1));
    out->parts.push_back(CylPart(0, 0, 0.15f, 0.3f, U(rng, 1.4f, 1.8f)));
    return true;
  }
  if (c == "bench") {
    const float w = U(rng, 1.0f, 1.5f);
    *out = Item{c, kWall, w, 0.4f, {Block(w, 0.4f, 0.4f, 0.46f)}, {}};
    AddLegs(out->parts, w, 0.4f, 0.4f, 0.05f);
    return true;
  }
  if (c == "radiator") {
    const float w = U(rng, 0.6f, 1.0f);
    *out = Item{c, kWall, w, 0.1f, {Block(w, 0.1f, 0.1f, 0.7f)}, {}};
    return true;
  }
  if (c == "aquarium") {
    *out = Item{
        c, kWall, 1.0f, 0.4f, {Block(1.0f, 0.4f, 0, 0.75f, 1), Block(1.0f, 0.4f, 0.75f, 1.3f)}, {}};
    return true;
  }
  if (c == "chest") {
    *out = Item{c, kWall, 0.9f, 0.5f, {Block(0.9f, 0.5f, 0, 0.5f)}, {}};
    return true;
  }
  return false;
}

Item Build(const std::string& c, Rng& rng) {
  const Placement kWall = Placement::kAgainstWall, kFree = Placement::kFree,
                  kMounted = Placement::kWallMounted;
  if (c == "bed") {
    const float w = U(rng, 1.0f, 1.8f), d = 2.05f, h = U(rng, 0.45f, 0.6f);
    Item it{c, kWall, w, d, {}, {}};
    it.parts.push_back(Block(w, d, 0.0f, h - 0.2f, 1));
    it.parts.push_back(Block(w - 0.04f, d - 0.1f, h - 0.2f, h));
    it.parts.push_back(BoxPart(-w / 2, 0, -d / 2, w / 2, 1.0f, -d / 2 + 0.06f, 1));
    return it;
  }
  if (c == "nightstand") return Item{c, kWall, 0.45f, 0.4f, {Block(0.45f, 0.4f, 0, 0.55f)}, {}};
  if (c == "wardrobe") {
    const float w = U(rng, 1.0f, 1.6f), h = U(rng, 1.9f, 2.2f);
    return Item{c, kWall, w, 0.6f, {Block(w, 0.6f, 0, h)}, {}};
  }
  if (c == "dresser") {
    const float w = U(rng, 0.9f, 1.3f);
    return Item{c, kWall, w, 0.5f, {Block(w, 0.5f, 0, U(rng, 0.8f, 0.95f))}, {}};
  }
  if (c == "desk") return Table(c, U(rng, 1.1f, 1.5f), 0.65f, U(rng, 0.72f, 0.76f), kWall);
  if (c == "office chair") return Chair(c, 0.5f, 1.0f, true);
  if (c == "dining chair") return Chair(c, 0.44f, 0.9f, false);
  if (c == "bookcase") {
    const float w = U(rng, 0.8f, 1.2f);
    return Item{c, kWall, w, 0.35f, {Block(w, 0.35f, 0, U(rng, 1.8f, 2.0f))}, {}};
  }
  if (c == "sofa" || c == "armchair") {
    const float w = c == "sofa" ? U(rng, 1.8f, 2.4f) : U(rng, 0.8f, 0.95f), d = 0.9f;
    Item it{c, c == "sofa" ? kWall : kFree, w, d, {}, {}};
    it.parts.push_back(Block(w, d, 0.0f, 0.42f));
    it.parts.push_back(BoxPart(-w / 2, 0.42f, -d / 2, w / 2, 0.85f, -d / 2 + 0.2f));
    it.parts.push_back(BoxPart(-w / 2, 0.42f, -d / 2, -w / 2 + 0.15f, 0.62f, d / 2));
    it.parts.push_back(BoxPart(w / 2 - 0.15f, 0.42f, -d / 2, w / 2, 0.62f, d / 2));
    return it;
  }
  if (c == "coffee table") return Table(c, U(rng, 0.9f, 1.2f), 0.6f, 0.45f, kFree);
  if (c == "side table") return Table(c, 0.5f, 0.5f, 0.55f, kWall);
  if (c == "dining table") return Table(c, U(rng, 1.4f, 1.8f), 0.9f, 0.76f, kFree);
  if (c == "tv stand") {
    const float w = U(rng, 1.2f, 1.6f);
    Item it{c, kWall, w, 0.4f, {Block(w, 0.4f, 0, 0.5f, 1)}, {}};
    it.parts.push_back(BoxPart(-w / 2 + 0.1f, 0.5f, -0.1f, w / 2 - 0.1f, 1.2f, -0.04f));
    return it;
  }
  if (c == "kitchen counter") {
    const float w = U(rng, 1.5f, 3.0f);
    return Item{c, kWall, w, 0.6f, {Block(w, 0.6f, 0, 0.9f)}, {}};
  }
  if (c == "kitchen island") return Item{c, kFree, 1.2f, 0.8f, {Block(1.2f, 0.8f, 0, 0.9f)}, {}};
  if (c == "wall cabinet") {
    const float w = U(rng, 0.8f, 1.6f), y0 = U(rng, 1.3f, 1.5f);
    return Item{c, kMounted, w, 0.35f, {Block(w, 0.35f, y0, y0 + U(rng, 0.5f, 0.7f))}, {}};
  }
  if (c == "wall shelf") {
    const float w = U(rng, 0.8f, 1.2f), y0 = U(rng, 1.2f, 1.6f);
    return Item{c, kMounted, w, 0.25f, {Block(w, 0.25f, y0, y0 + 0.04f)}, {}};
  }
  if (c == "fridge") return Item{c, kWall, 0.7f, 0.7f, {Block(0.7f, 0.7f, 0, 1.8f)}, {}};
  if (c == "stove") return Item{c, kWall, 0.6f, 0.6f, {Block(0.6f, 0.6f, 0, 0.9f)}, {}};
  if (c == "bathtub") {
    Item it{c, kWall, 1.7f, 0.75f, {}, {}};
    it.parts.push_back(Block(1.7f, 0.75f, 0, 0.55f));
    return it;
  }
  if (c == "toilet") {
    Item it{c, kWall, 0.4f, 0.65f, {}, {}};
    it.parts.push_back(BoxPart(-0.18f, 0, -0.1f, 0.18f, 0.42f, 0.32f));
    it.parts.push_back(BoxPart(-0.2f, 0, -0.32f, 0.2f, 0.78f, -0.12f));
    return it;
  }
  if (c == "sink") {
    Item it{c, kWall, 0.55f, 0.45f, {}, {}};
    it.parts.push_back(CylPart(0, -0.05f, 0.08f, 0, 0.7f, 1));
    it.parts.push_back(BoxPart(-0.27f, 0.7f, -0.22f, 0.27f, 0.88f, 0.22f));
    return it;
  }
  if (c == "washing machine") return Item{c, kWall, 0.6f, 0.6f, {Block(0.6f, 0.6f, 0, 0.85f)}, {}};
  if (c == "plant") {
    const float r = U(rng, 0.22f, 0.35f), h = U(rng, 0.9f, 1.5f);
    Item it{c, kFree, 2 * r, 2 * r, {}, {}};
    it.parts.push_back(CylPart(0, 0, 0.15f, 0, 0.3f, 1));
    it.parts.push_back(CylPart(0, 0, r, 0.3f, h));
    return it;
  }
  if (c == "floor lamp" || c == "coat rack") {
    const float h = c == "floor lamp" ? U(rng, 1.5f, 1.75f) : 1.75f;
    Item it{c, kFree, 0.4f, 0.4f, {}, {}};
    it.parts.push_back(CylPart(0, 0, 0.15f, 0, 0.03f, 1));
    it.parts.push_back(CylPart(0, 0, 0.015f, 0.03f, h, 1));
    if (c == "floor lamp")
      it.parts.push_back(CylPart(0, 0, 0.2f, h - 0.25f, h));
    else
      it.parts.push_back(CylPart(0, 0, 0.2f, h - 0.05f, h));
    return it;
  }
  if (c == "ottoman") return Item{c, kFree, 0.5f, 0.5f, {Block(0.5f, 0.5f, 0, 0.42f)}, {}};
  if (c == "piano") return Item{c, kWall, 1.5f, 0.6f, {Block(1.5f, 0.6f, 0, 1.25f)}, {}};
  if (c == "cabinet") {
    const float w = U(rng, 0.8f, 1.2f);
    return Item{c, kWall, w, 0.45f, {Block(w, 0.45f, 0, U(rng, 0.9f, 1.1f))}, {}};
  }
  if (c == "shoe rack") return Item{c, kWall, 0.8f, 0.3f, {Block(0.8f, 0.3f, 0, 0.5f)}, {}};
  if (c == "rug") {
    const float w = U(rng, 1.4f, 2.4f), d = U(rng, 1.0f, 1.8f);
    return Item{c, kFree, w, d, {Block(w, d, 0, 0.01f)}, {}};
  }
  if (Item decor; BuildDecor(c, rng, &decor)) return decor;
  return Item{c, kFree, 0.5f, 0.5f, {Block(0.5f, 0.5f, 0, 0.8f)}, {}};
}

// Base colours per class; instances vary around them.
Vec3f BaseColour(const std::string& c, Rng& rng) {
  static const std::map<std::string, std::vector<Vec3f>> kPalette = {
      {"bed", {{0.8f, 0.8f, 0.85f}, {0.55f, 0.65f, 0.8f}, {0.85f, 0.7f, 0.6f}}},
      {"sofa", {{0.35f, 0.35f, 0.4f}, {0.55f, 0.3f, 0.25f}, {0.3f, 0.45f, 0.35f}}},
      {"plant", {{0.2f, 0.55f, 0.2f}, {0.3f, 0.6f, 0.25f}}},
      {"fridge", {{0.9f, 0.9f, 0.9f}, {0.6f, 0.6f, 0.62f}}},
      {"bathtub", {{0.95f, 0.95f, 0.95f}}},
      {"toilet", {{0.95f, 0.95f, 0.95f}}},
      {"sink", {{0.92f, 0.92f, 0.95f}}},
      {"painting",
       {{0.75f, 0.2f, 0.15f}, {0.2f, 0.3f, 0.7f}, {0.85f, 0.7f, 0.2f}, {0.25f, 0.55f, 0.3f}}},
      {"mirror", {{0.8f, 0.85f, 0.9f}}},
      {"television", {{0.08f, 0.08f, 0.09f}}},
      {"fireplace", {{0.6f, 0.3f, 0.22f}, {0.85f, 0.83f, 0.8f}, {0.35f, 0.35f, 0.37f}}},
      {"staircase", {{0.55f, 0.38f, 0.22f}, {0.85f, 0.85f, 0.82f}}},
      {"vase", {{0.2f, 0.35f, 0.7f}, {0.9f, 0.9f, 0.88f}, {0.7f, 0.3f, 0.2f}}},
      {"statue", {{0.85f, 0.85f, 0.82f}, {0.55f, 0.45f, 0.3f}}},
      {"aquarium", {{0.35f, 0.6f, 0.75f}}},
  };
  auto it = kPalette.find(c);
  if (it != kPalette.end()) return it->second[rng.UniformInt(it->second.size())];
  // Wood, lacquer or metal for everything else.
  static const std::vector<Vec3f> kGeneric = {{0.55f, 0.38f, 0.22f}, {0.75f, 0.6f, 0.42f},
                                              {0.3f, 0.2f, 0.12f},   {0.85f, 0.85f, 0.82f},
                                              {0.2f, 0.2f, 0.22f},   {0.5f, 0.52f, 0.55f}};
  return kGeneric[rng.UniformInt(kGeneric.size())];
}

Vec3f Jitter(const Vec3f& c, Rng& rng) {
  Vec3f out = c;
  for (int i = 0; i < 3; ++i) out[i] = std::clamp(c[i] + U(rng, -0.08f, 0.08f), 0.02f, 1.0f);
  return out;
}

struct Wish {
  const char* name;
  float probability;
  int max_count;
};
using WishTable = std::map<std::string, std::vector<Wish>>;

// The items a room of `room_type` gets from `table`: each wish up to max_count times, each
// time with its probability, in table order.
std::vector<std::string> DrawWishes(const WishTable& table, const std::string& room_type,
                                    Rng& rng) {
  std::vector<std::string> out;
  const auto it = table.find(room_type);
  if (it == table.end()) return out;
  for (const Wish& w : it->second) {
    for (int k = 0; k < w.max_count; ++k) {
      if (rng.Bernoulli(w.probability)) out.emplace_back(w.name);
    }
  }
  return out;
}

}  // namespace

Item Make(const std::string& class_name, Rng& rng) {
  Item it = Build(class_name, rng);
  it.colour[0] = Jitter(BaseColour(class_name, rng), rng);
  it.colour[1] = Jitter(BaseColour("legs", rng), rng);
  return it;
}

std::vector<std::string> RoomWishList(const std::string& room_type, Rng& rng) {
  static const WishTable kWishes = {
      {"bedroom",
       {{"bed", 1, 1},
        {"wardrobe", 0.8f, 1},
        {"dresser", 0.5f, 1},
        {"nightstand", 0.8f, 2},
        {"desk", 0.2f, 1},
        {"wall shelf", 0.4f, 1},
        {"plant", 0.3f, 1},
        {"floor lamp", 0.3f, 1},
        {"rug", 0.3f, 1}}},
      {"living room",
       {{"sofa", 1, 1},
        {"piano", 0.15f, 1},
        {"tv stand", 0.8f, 1},
        {"bookcase", 0.5f, 1},
        {"coffee table", 0.9f, 1},
        {"armchair", 0.6f, 2},
        {"side table", 0.4f, 1},
        {"ottoman", 0.4f, 1},
        {"wall shelf", 0.4f, 1},
        {"plant", 0.6f, 2},
        {"floor lamp", 0.5f, 1},
        {"rug", 0.5f, 1}}},
      {"kitchen",
       {{"kitchen counter", 1, 2},
        {"fridge", 0.9f, 1},
        {"stove", 0.8f, 1},
        {"kitchen island", 0.3f, 1},
        {"wall cabinet", 0.9f, 2},
        {"plant", 0.2f, 1}}},
      {"dining room",
       {{"dining table", 1, 1},
        {"cabinet", 0.5f, 1},
        {"wall shelf", 0.3f, 1},
        {"plant", 0.4f, 1},
        {"floor lamp", 0.2f, 1}}},
      {"bathroom",
       {{"bathtub", 0.8f, 1},
        {"toilet", 1, 1},
        {"sink", 1, 1},
        {"washing machine", 0.2f, 1},
        {"wall cabinet", 0.5f, 1}}},
      {"office",
       {{"desk", 1, 1},
        {"bookcase", 0.8f, 2},
        {"cabinet", 0.4f, 1},
        {"wall shelf", 0.5f, 1},
        {"plant", 0.4f, 1},
        {"floor lamp", 0.3f, 1}}},
      {"hallway",
       {{"shoe rack", 0.5f, 1},
        {"coat rack", 0.5f, 1},
        {"side table", 0.3f, 1},
        {"wall shelf", 0.3f, 1},
        {"plant", 0.4f, 1}}},
      {"laundry",
       {{"washing machine", 1, 2},
        {"kitchen counter", 0.5f, 1},
        {"wall cabinet", 0.6f, 1},
        {"cabinet", 0.4f, 1}}},
  };
  return DrawWishes(kWishes, room_type, rng);
}

std::vector<std::string> RoomDecorWishList(const std::string& room_type, Rng& rng) {
  static const WishTable kWishes = {
      {"bedroom",
       {{"painting", 0.6f, 2},
        {"mirror", 0.4f, 1},
        {"chest", 0.3f, 1},
        {"television", 0.2f, 1},
        {"radiator", 0.3f, 1},
        {"vase", 0.2f, 1}}},
      {"living room",
       {{"fireplace", 0.5f, 1},
        {"painting", 0.8f, 2},
        {"television", 0.5f, 1},
        {"staircase", 0.25f, 1},
        {"vase", 0.4f, 1},
        {"statue", 0.2f, 1},
        {"clock", 0.25f, 1},
        {"aquarium", 0.15f, 1},
        {"radiator", 0.3f, 1}}},
      {"kitchen",
       {{"trash can", 0.7f, 1}, {"painting", 0.3f, 1}, {"clock", 0.15f, 1}, {"radiator", 0.2f, 1}}},
      {"dining room",
       {{"painting", 0.8f, 2},
        {"mirror", 0.3f, 1},
        {"vase", 0.4f, 1},
        {"clock", 0.3f, 1},
        {"fireplace", 0.2f, 1},
        {"statue", 0.15f, 1}}},
      {"bathroom",
       {{"mirror", 0.9f, 1},
        {"towel rack", 0.7f, 1},
        {"trash can", 0.5f, 1},
        {"shower", 0.3f, 1},
        {"hamper", 0.3f, 1},
        {"basket", 0.2f, 1}}},
      {"office",
       {{"painting", 0.5f, 1},
        {"trash can", 0.5f, 1},
        {"clock", 0.2f, 1},
        {"radiator", 0.3f, 1},
        {"television", 0.15f, 1},
        {"window", 0.5f, 1},
        {"globe", 0.2f, 1},
        {"speaker", 0.15f, 1},
        {"boxes", 0.2f, 1},
        {"treadmill", 0.1f, 1},
        {"exercise bike", 0.1f, 1}}},
      {"hallway",
       {{"painting", 0.7f, 2},
        {"mirror", 0.4f, 1},
        {"bench", 0.4f, 1},
        {"staircase", 0.3f, 1},
        {"umbrella stand", 0.3f, 1},
        {"vase", 0.3f, 1},
        {"clock", 0.2f, 1},
        {"radiator", 0.3f, 1},
        {"statue", 0.1f, 1}}},
      {"laundry",
       {{"trash can", 0.4f, 1},
        {"radiator", 0.3f, 1},
        {"mirror", 0.2f, 1},
        {"laundry basket", 0.6f, 1},
        {"ironing board", 0.4f, 1},
        {"hamper", 0.3f, 1},
        {"boxes", 0.3f, 1},
        {"window", 0.3f, 1}}},
  };
  std::vector<std::string> out = DrawWishes(kWishes, room_type, rng);
  // Largest first, as the furniture, so that the big ones find a wall.
  std::stable_sort(out.begin(), out.end(), [](const std::string& a, const std::string& b) {
    return (a == "staircase" || a == "fireplace") > (b == "staircase" || b == "fireplace");
  });
  return out;
}

}  // namespace safevln::furniture

namespace safevln {

const std::vector<FurnitureClassInfo>& FurnitureCatalogue() {
  static const std::vector<FurnitureClassInfo> kCatalogue = {
      {"bed", "low", 0.5f},
      {"nightstand", "box", 0.55f},
      {"wardrobe", "tall", 2.0f},
      {"dresser", "box", 0.85f},
      {"desk", "legs", 0.75f},
      {"office chair", "legs", 1.0f},
      {"dining chair", "legs", 0.9f},
      {"bookcase", "tall", 1.9f},
      {"sofa", "low", 0.85f},
      {"armchair", "low", 0.85f},
      {"coffee table", "low", 0.45f},
      {"side table", "legs", 0.55f},
      {"dining table", "legs", 0.76f},
      {"tv stand", "box", 1.2f},
      {"kitchen counter", "box", 0.9f},
      {"kitchen island", "box", 0.9f},
      {"wall cabinet", "overhang", 2.0f},
      {"wall shelf", "overhang", 1.6f},
      {"fridge", "tall", 1.8f},
      {"stove", "box", 0.9f},
      {"bathtub", "low", 0.55f},
      {"toilet", "low", 0.78f},
      {"sink", "thin", 0.88f},
      {"washing machine", "box", 0.85f},
      {"plant", "thin", 1.2f},
      {"floor lamp", "thin", 1.6f},
      {"coat rack", "thin", 1.75f},
      {"ottoman", "low", 0.42f},
      {"piano", "tall", 1.25f},
      {"cabinet", "box", 1.0f},
      {"shoe rack", "low", 0.5f},
      {"rug", "flat", 0.01f},
      // Landmarks::kRich only.
      {"painting", "flat", 2.0f},
      {"mirror", "flat", 1.9f},
      {"television", "flat", 1.8f},
      {"towel rack", "flat", 1.4f},
      {"fireplace", "box", 1.15f},
      {"staircase", "tall", 2.4f},
      {"vase", "thin", 0.75f},
      {"trash can", "low", 0.5f},
      {"umbrella stand", "thin", 0.6f},
      {"clock", "tall", 2.05f},
      {"statue", "thin", 1.8f},
      {"bench", "legs", 0.46f},
      {"radiator", "low", 0.7f},
      {"aquarium", "box", 1.3f},
      {"chest", "box", 0.5f},
  };
  static const std::vector<FurnitureClassInfo> kAll = [] {
    std::vector<FurnitureClassInfo> all = kCatalogue;
    for (const char* name : {"window",
                             "curtains",
                             "microwave",
                             "globe",
                             "basket",
                             "laundry basket",
                             "stool",
                             "rocking chair",
                             "bean bag",
                             "guitar",
                             "speaker",
                             "treadmill",
                             "exercise bike",
                             "ironing board",
                             "dishwasher",
                             "water cooler",
                             "fan",
                             "fire extinguisher",
                             "suitcase",
                             "boxes",
                             "crib",
                             "dog bed",
                             "hamper",
                             "wine rack",
                             "pillar",
                             "shower",
                             "bar",
                             "pool table",
                             "ping pong table",
                             "tree"}) {
      const auto* d = furniture::FindSimpleDecor(name);
      const bool flat = d->placement == furniture::Placement::kWallMounted;
      all.push_back({name, flat ? "flat" : d->cylinder ? "thin" : "box", d->y1});
    }
    return all;
  }();
  return kAll;
}

}  // namespace safevln
