// Habitat .navmesh files: NavMeshSetHeader {magic 'MSET', version, numTiles, dtNavMeshParams},
// [v2: habitat-sim's NavMeshSettings struct written raw], then per tile {dtTileRef (32-bit),
// dataSize, Detour tile data}. Little-endian, as written by habitat-sim on x86/ARM.
#include <cmath>
#include <cstring>
#include <string>

#include "navmesh_state.h"
#include "navmesh_tile_check.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/navmesh/navmesh.h"

namespace safevln {

using navmesh_internal::NavMeshState;

namespace {

constexpr int kSetMagic = 'M' << 24 | 'S' << 16 | 'E' << 8 | 'T';
constexpr int kWriteVersion = 1;

struct SetHeader {
  int magic;
  int version;
  int num_tiles;
  dtNavMeshParams params;
};
struct TileHeader {
  dtTileRef tile_ref;
  int data_size;
};
static_assert(sizeof(dtTileRef) == 4, "Habitat files use 32-bit tile refs");
static_assert(sizeof(SetHeader) == 40 && sizeof(TileHeader) == 8, "Habitat layout");

// habitat-sim wrote its NavMeshSettings struct raw, and its layout changed over releases:
// 13 floats + 2 vec3f bounds + 3 bools (80 bytes with padding) in older versions, 13 floats +
// 4 bools (56 bytes) in newer ones. The block size is not stored, so it is found by locating
// a valid first tile header behind it.
constexpr size_t kSettingsLayouts[] = {56, 80};
constexpr size_t kMaxSettingsScan = 256;

template <typename T>
T ReadPod(const std::string& bytes, size_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof(T));
  return v;
}

bool PlausibleTileAt(const std::string& bytes, size_t offset) {
  if (offset + sizeof(TileHeader) + sizeof(int) > bytes.size()) return false;
  const TileHeader th = ReadPod<TileHeader>(bytes, offset);
  const size_t data = offset + sizeof(TileHeader);
  return th.tile_ref != 0 && th.data_size >= static_cast<int>(sizeof(dtMeshHeader)) &&
         data + static_cast<size_t>(th.data_size) <= bytes.size() &&
         ReadPod<int>(bytes, data) == DT_NAVMESH_MAGIC;
}

void ParseHabitatSettings(const std::string& bytes, size_t offset, size_t size,
                          NavMeshSettings* s) {
  if (size < 13 * sizeof(float)) return;
  float f[13];
  std::memcpy(f, bytes.data() + offset, sizeof(f));
  s->cell_size = f[0];
  s->cell_height = f[1];
  s->agent_height = f[2];
  s->agent_radius = f[3];
  s->agent_max_climb = f[4];
  s->agent_max_slope_deg = f[5];
  s->region_min_size = f[6];
  s->region_merge_size = f[7];
  s->edge_max_len = f[8];
  s->edge_max_error = f[9];
  // A float far outside int's range cannot be cast (undefined); -1 fails Validate() instead.
  s->verts_per_poly = std::fabs(f[10]) < 1e6f ? static_cast<int>(f[10]) : -1;
  s->detail_sample_dist = f[11];
  s->detail_sample_max_error = f[12];
  const size_t bools = size == 80 ? 76 : 52;
  if (bools + 3 <= size) {
    s->filter_low_hanging_obstacles = bytes[offset + bools] != 0;
    s->filter_ledge_spans = bytes[offset + bools + 1] != 0;
    s->filter_walkable_low_height_spans = bytes[offset + bools + 2] != 0;
  }
}

// Returns the size of the v2 settings block starting at `offset`.
size_t FindSettingsBlock(const std::string& path, const std::string& bytes, size_t offset,
                         int num_tiles) {
  if (num_tiles == 0) return std::min(kSettingsLayouts[0], bytes.size() - offset);
  for (size_t size : kSettingsLayouts) {
    if (PlausibleTileAt(bytes, offset + size)) return size;
  }
  for (size_t size = 0; size <= kMaxSettingsScan; size += 4) {
    if (PlausibleTileAt(bytes, offset + size)) return size;
  }
  ThrowInput(path, "settings",
             "version-2 settings block not followed by a Detour tile (truncated or corrupt)");
}

navmesh_internal::DtNavMeshPtr ReadTiles(const std::string& path, const std::string& bytes,
                                         const SetHeader& header, size_t offset) {
  if (const std::string problem = navmesh_internal::NavMeshParamsProblem(header.params);
      !problem.empty()) {
    ThrowInput(path, "params", problem);
  }
  navmesh_internal::DtNavMeshPtr nav(dtAllocNavMesh());
  if (!nav || dtStatusFailed(nav->init(&header.params))) {
    ThrowInput(path, "params", "Detour rejected the navmesh parameters (maxTiles/maxPolys)");
  }
  for (int i = 0; i < header.num_tiles; ++i) {
    const std::string field = "tile " + std::to_string(i);
    if (offset + sizeof(TileHeader) > bytes.size()) {
      ThrowInput(path, field, "truncated: tile header missing");
    }
    const TileHeader th = ReadPod<TileHeader>(bytes, offset);
    offset += sizeof(TileHeader);
    if (th.tile_ref == 0 || th.data_size == 0) break;  // habitat-sim stops here too
    if (th.data_size < 0 || offset + static_cast<size_t>(th.data_size) > bytes.size()) {
      ThrowInput(path, field,
                 "truncated: expected " + std::to_string(th.data_size) + " bytes of tile data, " +
                     std::to_string(bytes.size() - offset) + " left");
    }
    auto* data = static_cast<unsigned char*>(dtAlloc(th.data_size, DT_ALLOC_PERM));
    std::memcpy(data, bytes.data() + offset, th.data_size);
    if (const std::string problem = navmesh_internal::TileDataProblem(data, th.data_size);
        !problem.empty()) {
      dtFree(data);
      ThrowInput(path, field, "damaged Detour tile data: " + problem);
    }
    offset += th.data_size;
    const dtStatus st = nav->addTile(data, th.data_size, DT_TILE_FREE_DATA, th.tile_ref, nullptr);
    if (dtStatusFailed(st)) {
      dtFree(data);
      ThrowInput(path, field,
                 (st & DT_WRONG_VERSION)
                     ? "Detour tile data version is not " + std::to_string(DT_NAVMESH_VERSION)
                 : (st & DT_WRONG_MAGIC) ? std::string("Detour tile data has a wrong magic")
                                         : std::string("Detour rejected the tile data"));
    }
  }
  return nav;
}

}  // namespace

void NavMesh::Save(const std::string& path) const {
  const NavMeshState& s = *state_;
  SetHeader header{};
  header.magic = kSetMagic;
  header.version = kWriteVersion;
  std::string tiles;
  if (s.nav) {
    const dtNavMesh* nav = s.nav.get();
    std::memcpy(&header.params, nav->getParams(), sizeof(dtNavMeshParams));
    for (int i = 0; i < nav->getMaxTiles(); ++i) {
      const dtMeshTile* tile = nav->getTile(i);
      if (tile == nullptr || tile->header == nullptr || tile->dataSize == 0) continue;
      ++header.num_tiles;
      const TileHeader th{nav->getTileRef(tile), tile->dataSize};
      tiles.append(reinterpret_cast<const char*>(&th), sizeof(th));
      tiles.append(reinterpret_cast<const char*>(tile->data), tile->dataSize);
    }
  }
  std::string bytes(reinterpret_cast<const char*>(&header), sizeof(header));
  WriteFileAtomic(path, bytes + tiles);
}

NavMesh NavMesh::Load(const std::string& path) {
  const std::string bytes = ReadFileBytes(path);
  if (bytes.size() < sizeof(SetHeader)) {
    ThrowInput(path, "header",
               "truncated: " + std::to_string(bytes.size()) + " bytes, a .navmesh header needs " +
                   std::to_string(sizeof(SetHeader)));
  }
  const SetHeader header = ReadPod<SetHeader>(bytes, 0);
  if (header.magic != kSetMagic) ThrowInput(path, "magic", "expected 'MSET' (.navmesh file)");
  if (header.version != 1 && header.version != 2) {
    ThrowInput(path, "version", "expected 1 or 2, got " + std::to_string(header.version));
  }
  if (header.num_tiles < 0 || header.num_tiles > header.params.maxTiles) {
    ThrowInput(path, "numTiles",
               "expected 0.." + std::to_string(header.params.maxTiles) + ", got " +
                   std::to_string(header.num_tiles));
  }
  auto state = std::make_unique<NavMeshState>();
  size_t offset = sizeof(SetHeader);
  if (header.version == 2) {
    const size_t size = FindSettingsBlock(path, bytes, offset, header.num_tiles);
    ParseHabitatSettings(bytes, offset, size, &state->settings);
    offset += size;
  }
  state->nav = ReadTiles(path, bytes, header, offset);
  navmesh_internal::IndexNavMesh(*state);
  if (state->all.polys.empty()) ThrowInput(path, "navmesh", "no navigable area");
  return NavMesh(std::move(state));
}

}  // namespace safevln
