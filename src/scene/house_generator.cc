#include "safevln/scene/house_generator.h"

#include <algorithm>
#include <cmath>

#include "furniture.h"
#include "safevln/core/error.h"

namespace safevln {
namespace {

struct Rect {
  float x0, z0, x1, z1;
  float W() const { return x1 - x0; }
  float D() const { return z1 - z0; }
  float Area() const { return W() * D(); }
  bool Overlaps(const Rect& o, float margin = 0) const {
    return x0 < o.x1 + margin && o.x0 < x1 + margin && z0 < o.z1 + margin && o.z0 < z1 + margin;
  }
};

// A wall line (x = c when vertical, z = c otherwise) spanning [a, b] along the other axis.
struct WallLine {
  bool vertical;
  float c, a, b;
};

struct Opening {
  bool vertical;
  float c, a, b;
  bool archway;
};

float U(Rng& rng, float lo, float hi) { return static_cast<float>(rng.Uniform(lo, hi)); }

// Adds a quad (p0, p1, p2, p3 counter-clockwise seen from the front).
void AddQuad(Mesh& m, const Vec3f& p0, const Vec3f& p1, const Vec3f& p2, const Vec3f& p3,
             uint32_t material, const TriangleLabel& label) {
  const uint32_t b = static_cast<uint32_t>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), {p0, p1, p2, p3});
  m.triangles.push_back({b, b + 1, b + 2});
  m.triangles.push_back({b, b + 2, b + 3});
  for (int k = 0; k < 2; ++k) {
    m.triangle_material.push_back(material);
    m.triangle_labels.push_back(label);
  }
}

void AddFloor(Mesh& m, const Rect& r, float y, uint32_t mat, const TriangleLabel& l) {
  AddQuad(m, {r.x0, y, r.z0}, {r.x0, y, r.z1}, {r.x1, y, r.z1}, {r.x1, y, r.z0}, mat, l);
}
void AddCeiling(Mesh& m, const Rect& r, float y, uint32_t mat, const TriangleLabel& l) {
  AddQuad(m, {r.x0, y, r.z0}, {r.x1, y, r.z0}, {r.x1, y, r.z1}, {r.x0, y, r.z1}, mat, l);
}

// Binary space partition of the footprint into rooms; records the split lines.
std::vector<Rect> SplitRooms(const Rect& outer, int n, float min_side, Rng& rng,
                             std::vector<WallLine>& lines) {
  std::vector<Rect> rooms = {outer};
  while (static_cast<int>(rooms.size()) < n) {
    int best = -1;
    for (int i = 0; i < static_cast<int>(rooms.size()); ++i) {
      const float side = std::max(rooms[i].W(), rooms[i].D());
      if (side >= 2 * min_side && (best < 0 || rooms[i].Area() > rooms[best].Area())) best = i;
    }
    if (best < 0) break;
    Rect r = rooms[best];
    const bool split_x = r.W() >= r.D();
    const float len = split_x ? r.W() : r.D();
    const float lo = std::max(0.35f, min_side / len), hi = std::min(0.65f, 1 - min_side / len);
    const float f = lo < hi ? U(rng, lo, hi) : 0.5f;
    Rect a = r, b = r;
    if (split_x) {
      const float c = r.x0 + f * len;
      a.x1 = b.x0 = c;
      lines.push_back({true, c, r.z0, r.z1});
    } else {
      const float c = r.z0 + f * len;
      a.z1 = b.z0 = c;
      lines.push_back({false, c, r.x0, r.x1});
    }
    rooms[best] = a;
    rooms.push_back(b);
  }
  return rooms;
}

// The shared boundary of two rooms, if it is long enough for a door.
bool SharedEdge(const Rect& a, const Rect& b, Opening& out) {
  constexpr float kEps = 1e-4f;
  if (std::abs(a.x1 - b.x0) < kEps || std::abs(b.x1 - a.x0) < kEps) {
    out = {true, std::abs(a.x1 - b.x0) < kEps ? a.x1 : a.x0, std::max(a.z0, b.z0),
           std::min(a.z1, b.z1), false};
  } else if (std::abs(a.z1 - b.z0) < kEps || std::abs(b.z1 - a.z0) < kEps) {
    out = {false, std::abs(a.z1 - b.z0) < kEps ? a.z1 : a.z0, std::max(a.x0, b.x0),
           std::min(a.x1, b.x1), false};
  } else {
    return false;
  }
  return out.b - out.a >= 1.6f;
}

std::vector<Opening> PlaceDoors(const std::vector<Rect>& rooms, const HouseConfig& cfg, Rng& rng) {
  const int n = static_cast<int>(rooms.size());
  std::vector<std::pair<int, int>> edges;
  std::vector<Opening> shared;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      Opening o;
      if (SharedEdge(rooms[i], rooms[j], o)) {
        edges.emplace_back(i, j);
        shared.push_back(o);
      }
    }
  }
  // Random spanning tree (Kruskal over a shuffled edge list) plus a few loops.
  std::vector<int> order(edges.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.UniformInt(i)]);
  std::vector<int> parent(n);
  for (int i = 0; i < n; ++i) parent[i] = i;
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<Opening> doors;
  for (int e : order) {
    const int ra = find(edges[e].first), rb = find(edges[e].second);
    const bool tree = ra != rb;
    if (!tree && !rng.Bernoulli(cfg.extra_door_probability)) continue;
    parent[ra] = rb;
    Opening o = shared[e];
    o.archway = rng.Bernoulli(cfg.archway_probability);
    const float width = o.archway ? std::min(U(rng, 1.2f, 2.0f), o.b - o.a - 0.4f)
                                  : U(rng, cfg.door_min_width_m, cfg.door_max_width_m);
    const float start = U(rng, o.a + 0.2f, o.b - 0.2f - width);
    o.a = start;
    o.b = start + width;
    doors.push_back(o);
  }
  return doors;
}

void AddWalls(Mesh& m, const std::vector<WallLine>& lines, const std::vector<Opening>& doors,
              const HouseConfig& cfg, uint32_t mat, int32_t wall_class, int32_t& next_instance) {
  const float t = cfg.wall_thickness_m / 2, h = cfg.wall_height_m;
  auto emit = [&](bool vertical, float c, float a, float b, float y0, float y1) {
    if (b - a < 1e-3f) return;
    const TriangleLabel label{next_instance++, wall_class, -1};
    Aabb box;
    box.Extend(vertical ? Vec3f(c - t, y0, a) : Vec3f(a, y0, c - t));
    box.Extend(vertical ? Vec3f(c + t, y1, b) : Vec3f(b, y1, c + t));
    m.AddBox(box, mat, label);
  };
  for (const WallLine& w : lines) {
    std::vector<Opening> cuts;
    for (const Opening& d : doors) {
      if (d.vertical == w.vertical && std::abs(d.c - w.c) < 1e-4f && d.a < w.b && d.b > w.a) {
        cuts.push_back(d);
      }
    }
    std::sort(cuts.begin(), cuts.end(),
              [](const Opening& x, const Opening& y) { return x.a < y.a; });
    float cursor = w.a - t;
    for (const Opening& d : cuts) {
      emit(w.vertical, w.c, cursor, d.a, 0, h);
      emit(w.vertical, w.c, d.a, d.b, d.archway ? 2.3f : cfg.door_height_m, h);  // lintel
      cursor = d.b;
    }
    emit(w.vertical, w.c, cursor, w.b + t, 0, h);
  }
}

// `small_area_m2`: rooms below it become bathrooms, laundries and hallways (at most four).
std::vector<std::string> AssignRoomTypes(const std::vector<Rect>& rooms, float small_area_m2,
                                         Rng& rng) {
  std::vector<int> by_area(rooms.size());
  for (size_t i = 0; i < rooms.size(); ++i) by_area[i] = static_cast<int>(i);
  std::sort(by_area.begin(), by_area.end(),
            [&](int a, int b) { return rooms[a].Area() > rooms[b].Area(); });
  std::vector<std::string> types(rooms.size());
  static const char* kLarge[] = {"living room", "kitchen", "bedroom", "dining room",
                                 "bedroom",     "office",  "bedroom", "office"};
  static const char* kSmall[] = {"bathroom", "laundry", "bathroom", "hallway"};
  size_t large = 0, small = 0;
  for (int idx : by_area) {
    const Rect& r = rooms[idx];
    const float aspect = std::max(r.W(), r.D()) / std::min(r.W(), r.D());
    if (aspect > 2.4f && types[by_area[0]] != "" && rng.Bernoulli(0.7)) {
      types[idx] = "hallway";
    } else if (r.Area() < small_area_m2 && small < 4) {
      types[idx] = kSmall[small++];
    } else {
      types[idx] = kLarge[large++ % 8];
    }
  }
  return types;
}

// Footprint of an item at (cx, cz) with rotation r (quarter turns).
Rect Footprint(const furniture::Item& it, float cx, float cz, int r) {
  const float hw = (r % 2 ? it.depth_m : it.width_m) / 2,
              hd = (r % 2 ? it.width_m : it.depth_m) / 2;
  return {cx - hw, cz - hd, cx + hw, cz + hd};
}

Vec3f RotateLocal(const Vec3f& p, int r) {
  switch (r) {
    case 1:
      return {p.z(), p.y(), -p.x()};
    case 2:
      return {-p.x(), p.y(), -p.z()};
    case 3:
      return {-p.z(), p.y(), p.x()};
    default:
      return p;
  }
}

void EmitItem(Mesh& m, const furniture::Item& it, float cx, float cz, int r, int32_t room,
              int32_t instance) {
  const uint32_t mat0 = m.AddMaterial(it.class_name, it.colour[0]);
  const uint32_t mat1 = m.AddMaterial(it.class_name + " frame", it.colour[1]);
  const TriangleLabel label{instance, m.ClassId(it.class_name), room};
  for (const furniture::Part& p : it.parts) {
    const Vec3f a = RotateLocal(p.min, r), b = RotateLocal(p.max, r);
    Aabb box;
    box.Extend(a + Vec3f(cx, 0, cz));
    box.Extend(b + Vec3f(cx, 0, cz));
    const uint32_t mat = p.colour_slot ? mat1 : mat0;
    if (p.cylinder) {
      const Vec3f c = (box.min + box.max) / 2;
      m.AddCylinder({c.x(), box.min.y(), c.z()}, (box.max.x() - box.min.x()) / 2,
                    box.max.y() - box.min.y(), 16, mat, label);
    } else {
      m.AddBox(box, mat, label);
    }
  }
}

struct RoomPlacer {
  Rect inner;                 // room minus walls
  std::vector<Rect> floor;    // occupied floor footprints (items, door keep-outs, pits)
  std::vector<Rect> mounted;  // wall-mounted footprints

  // Tries to find a pose for `it`; returns false when none fits.
  bool Place(const furniture::Item& it, Rng& rng, float& cx, float& cz, int& r) {
    for (int attempt = 0; attempt < 30; ++attempt) {
      if (it.placement == furniture::Placement::kFree) {
        r = static_cast<int>(rng.UniformInt(4));
        const Rect f0 = Footprint(it, 0, 0, r);
        const float mx = -f0.x0 + 0.3f, mz = -f0.z0 + 0.3f;
        if (inner.W() < 2 * mx || inner.D() < 2 * mz) continue;
        cx = U(rng, inner.x0 + mx, inner.x1 - mx);
        cz = U(rng, inner.z0 + mz, inner.z1 - mz);
      } else {
        // Back against a wall: 0 north (-z), 1 west (-x), 2 south (+z), 3 east (+x).
        r = static_cast<int>(rng.UniformInt(4));
        const float along = r % 2 ? inner.D() : inner.W();
        if (along < it.width_m + 0.1f) continue;
        const float s = U(rng, it.width_m / 2 + 0.05f, along - it.width_m / 2 - 0.05f);
        const float off = it.depth_m / 2 + 0.01f;
        if (r == 0) cx = inner.x0 + s, cz = inner.z0 + off;
        if (r == 2) cx = inner.x0 + s, cz = inner.z1 - off;
        if (r == 1) cx = inner.x0 + off, cz = inner.z0 + s;
        if (r == 3) cx = inner.x1 - off, cz = inner.z0 + s;
      }
      const Rect f = Footprint(it, cx, cz, r);
      auto& layer = it.placement == furniture::Placement::kWallMounted ? mounted : floor;
      const bool clash = std::any_of(layer.begin(), layer.end(),
                                     [&](const Rect& o) { return f.Overlaps(o, 0.08f); });
      if (!clash) {
        layer.push_back(f);
        return true;
      }
    }
    return false;
  }
};

// A sunken, non-walkable pit cut out of the floor of `room`; returns its rect.
Rect AddPit(Mesh& m, const Rect& room, const Rect& pit, uint32_t floor_mat, uint32_t pit_mat,
            const TriangleLabel& floor_label, const TriangleLabel& pit_label) {
  AddFloor(m, {room.x0, room.z0, pit.x0, room.z1}, 0, floor_mat, floor_label);
  AddFloor(m, {pit.x1, room.z0, room.x1, room.z1}, 0, floor_mat, floor_label);
  AddFloor(m, {pit.x0, room.z0, pit.x1, pit.z0}, 0, floor_mat, floor_label);
  AddFloor(m, {pit.x0, pit.z1, pit.x1, room.z1}, 0, floor_mat, floor_label);
  const float depth = -0.9f;
  AddFloor(m, pit, depth, pit_mat, pit_label);
  // Inward-facing side walls of the pit.
  AddQuad(m, {pit.x0, depth, pit.z0}, {pit.x1, depth, pit.z0}, {pit.x1, 0, pit.z0},
          {pit.x0, 0, pit.z0}, pit_mat, pit_label);
  AddQuad(m, {pit.x1, depth, pit.z1}, {pit.x0, depth, pit.z1}, {pit.x0, 0, pit.z1},
          {pit.x1, 0, pit.z1}, pit_mat, pit_label);
  AddQuad(m, {pit.x0, depth, pit.z1}, {pit.x0, depth, pit.z0}, {pit.x0, 0, pit.z0},
          {pit.x0, 0, pit.z1}, pit_mat, pit_label);
  AddQuad(m, {pit.x1, depth, pit.z0}, {pit.x1, depth, pit.z1}, {pit.x1, 0, pit.z1},
          {pit.x1, 0, pit.z0}, pit_mat, pit_label);
  return pit;
}

Vec3f FloorColour(Rng& rng) {
  static const Vec3f kFloors[] = {{0.62f, 0.45f, 0.3f},  {0.75f, 0.62f, 0.45f},
                                  {0.55f, 0.55f, 0.55f}, {0.82f, 0.8f, 0.75f},
                                  {0.4f, 0.42f, 0.5f},   {0.6f, 0.5f, 0.45f}};
  Vec3f c = kFloors[rng.UniformInt(6)];
  for (int i = 0; i < 3; ++i) c[i] = std::clamp(c[i] + U(rng, -0.06f, 0.06f), 0.0f, 1.0f);
  return c;
}

}  // namespace

void HouseConfig::Validate() const {
  if (min_rooms < 1 || max_rooms < min_rooms)
    throw ConfigError("house.rooms", "need 1 <= min <= max");
  if (min_room_side_m < 1.5f) throw ConfigError("house.min_room_side_m", "must be >= 1.5");
  if (wall_height_m < 2.0f) throw ConfigError("house.wall_height_m", "must be >= 2.0");
  if (door_min_width_m < 0.5f || door_max_width_m < door_min_width_m) {
    throw ConfigError("house.door_width", "need 0.5 <= min <= max");
  }
}

Mesh GenerateHouse(const HouseConfig& cfg, Rng& rng) {
  cfg.Validate();
  const int n = static_cast<int>(rng.UniformInt(cfg.min_rooms, cfg.max_rooms));
  const float area = n * cfg.room_area_m2 * U(rng, 0.85f, 1.15f);
  const float aspect = U(rng, 1.0f, 1.6f);
  const float w = std::sqrt(area * aspect), d = area / w;
  const Rect outer{-w / 2, -d / 2, w / 2, d / 2};
  std::vector<WallLine> lines = {{true, outer.x0, outer.z0, outer.z1},
                                 {true, outer.x1, outer.z0, outer.z1},
                                 {false, outer.z0, outer.x0, outer.x1},
                                 {false, outer.z1, outer.x0, outer.x1}};
  const std::vector<Rect> rects = SplitRooms(outer, n, cfg.min_room_side_m, rng, lines);
  const std::vector<Opening> doors = PlaceDoors(rects, cfg, rng);
  // Rich houses follow R2R's homes, which have more bathrooms and hallways than rooms under
  // 9 m2 give (3 bathrooms in the 410 rooms of the templated benchmark's 47 houses).
  const float small_area_m2 = cfg.landmarks == HouseConfig::Landmarks::kRich ? 13.0f : 9.0f;
  const std::vector<std::string> types = AssignRoomTypes(rects, small_area_m2, rng);

  Mesh m;
  const Vec3f wall_colour(U(rng, 0.8f, 0.95f), U(rng, 0.78f, 0.92f), U(rng, 0.72f, 0.9f));
  const uint32_t wall_mat = m.AddMaterial("wall", wall_colour);
  const uint32_t ceiling_mat = m.AddMaterial("ceiling", Vec3f(0.95f, 0.95f, 0.95f));
  const uint32_t pit_mat = m.AddMaterial("pit", Vec3f(0.25f, 0.45f, 0.6f));
  const int32_t wall_class = m.ClassId("wall"), floor_class = m.ClassId("floor");
  const int32_t ceiling_class = m.ClassId("ceiling"), pit_class = m.ClassId("pit");
  int32_t instance = 0;
  AddWalls(m, lines, doors, cfg, wall_mat, wall_class, instance);

  int largest = 0;
  for (int i = 1; i < static_cast<int>(rects.size()); ++i) {
    if (rects[i].Area() > rects[largest].Area()) largest = i;
  }
  for (int i = 0; i < static_cast<int>(rects.size()); ++i) {
    const Rect& r = rects[i];
    Room room;
    room.type = types[i];
    room.bounds.Extend({r.x0, 0, r.z0});
    room.bounds.Extend({r.x1, cfg.wall_height_m, r.z1});
    m.rooms.push_back(room);
    const uint32_t floor_mat = m.AddMaterial("floor", FloorColour(rng));
    const TriangleLabel floor_label{instance++, floor_class, i};
    const float t = cfg.wall_thickness_m / 2;
    RoomPlacer placer{{r.x0 + t, r.z0 + t, r.x1 - t, r.z1 - t}, {}, {}};
    for (const Opening& o : doors) {
      // Keep a 1 m deep clearance on both sides of every doorway.
      const Rect keep = o.vertical ? Rect{o.c - 1.0f, o.a - 0.15f, o.c + 1.0f, o.b + 0.15f}
                                   : Rect{o.a - 0.15f, o.c - 1.0f, o.b + 0.15f, o.c + 1.0f};
      placer.floor.push_back(keep);
      placer.mounted.push_back(keep);
    }
    const bool pit =
        i == largest && r.W() > 4.5f && r.D() > 4.0f && rng.Bernoulli(cfg.pit_probability);
    if (pit) {
      const float pw = U(rng, 1.2f, 2.0f), pd = U(rng, 1.0f, 1.6f);
      const float px = U(rng, placer.inner.x0 + 0.8f, placer.inner.x1 - 0.8f - pw);
      const float pz = U(rng, placer.inner.z0 + 0.8f, placer.inner.z1 - 0.8f - pd);
      const Rect pr{px, pz, px + pw, pz + pd};
      placer.floor.push_back(
          AddPit(m, r, pr, floor_mat, pit_mat, floor_label, {instance++, pit_class, i}));
    } else {
      AddFloor(m, r, 0, floor_mat, floor_label);
    }
    if (cfg.ceiling)
      AddCeiling(m, r, cfg.wall_height_m, ceiling_mat, {instance++, ceiling_class, i});
    for (const std::string& name : furniture::RoomWishList(types[i], rng)) {
      if (!rng.Bernoulli(std::min(1.0f, cfg.furniture_density))) continue;
      const furniture::Item it = furniture::Make(name, rng);
      float cx = 0, cz = 0;
      int rot = 0;
      if (!placer.Place(it, rng, cx, cz, rot)) continue;
      EmitItem(m, it, cx, cz, rot, i, instance++);
      if (name == "desk") {  // a chair in front of the desk
        const furniture::Item chair = furniture::Make("office chair", rng);
        const Vec3f front = RotateLocal(Vec3f(0, 0, it.depth_m / 2 + 0.3f), rot);
        EmitItem(m, chair, cx + front.x(), cz + front.z(), (rot + 2) % 4, i, instance++);
      } else if (name == "dining table") {  // chairs along both long sides
        for (int side : {-1, 1}) {
          for (float s : {-0.35f, 0.35f}) {
            const furniture::Item chair = furniture::Make("dining chair", rng);
            const Vec3f off =
                RotateLocal(Vec3f(s * it.width_m, 0, side * (it.depth_m / 2 + 0.3f)), rot);
            EmitItem(m, chair, cx + off.x(), cz + off.z(), side > 0 ? (rot + 2) % 4 : rot, i,
                     instance++);
          }
        }
      }
    }
    if (cfg.landmarks != HouseConfig::Landmarks::kRich) continue;
    for (const std::string& name : furniture::RoomDecorWishList(types[i], rng)) {
      const furniture::Item it = furniture::Make(name, rng);
      float cx = 0, cz = 0;
      int rot = 0;
      if (placer.Place(it, rng, cx, cz, rot)) EmitItem(m, it, cx, cz, rot, i, instance++);
    }
  }
  m.CheckConsistent();
  return m;
}

}  // namespace safevln
