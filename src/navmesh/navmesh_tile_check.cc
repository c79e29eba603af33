#include "navmesh_tile_check.h"

#include <cmath>
#include <cstdint>

namespace safevln {
namespace navmesh_internal {
namespace {

// Detour's tile layout (dtNavMesh::addTile): the header and then these arrays, each padded
// to 4 bytes, in this order.
struct TileArrays {
  const float* verts = nullptr;
  const dtPoly* polys = nullptr;
  const dtPolyDetail* detail_meshes = nullptr;
  const float* detail_verts = nullptr;
  const unsigned char* detail_tris = nullptr;
  const dtBVNode* bv_nodes = nullptr;
  const dtOffMeshConnection* off_mesh = nullptr;
};

// Detour allocates one dtMeshTile per slot up front; Habitat scenes use a single tile.
constexpr int kMaxTiles = 1 << 16;

// Detour's closest-point search squares distances in float and keeps the edge with the
// smallest finite one; beyond about 1e19 m every square is infinite, no edge is kept and it
// reads through a null pointer. Real tiles are buildings: a kilometre-scale bound keeps every
// square finite with a wide margin.
constexpr float kMaxCoordinateM = 1e6f;
// Recast places vertices inside the tile bounds up to a cell; this margin is generous.
constexpr float kBoundsMarginM = 1.0f;

size_t Align4(size_t n) { return (n + 3) & ~size_t{3}; }

// Bits of dtNavMesh's tile/polygon reference fields: log2 of the next power of two.
int Log2Ceil(int n) {
  int bits = 0;
  while ((int64_t{1} << bits) < n) ++bits;
  return bits;
}

bool AllFinite(const float* v, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

// Index of the first of `n` xyz vertices outside the header bounds (plus the margin), or -1.
int64_t FirstVertexOutside(const dtMeshHeader& h, const float* v, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      const float x = v[3 * i + k];
      if (!(x >= h.bmin[k] - kBoundsMarginM && x <= h.bmax[k] + kBoundsMarginM)) {
        return static_cast<int64_t>(i);
      }
    }
  }
  return -1;
}

// Locates the arrays; "" when the counts are non-negative and the arrays fit in `size`.
std::string LocateArrays(const unsigned char* data, size_t size, const dtMeshHeader& h,
                         TileArrays* a) {
  const int64_t counts[] = {h.vertCount,       h.polyCount,      h.maxLinkCount, h.detailMeshCount,
                            h.detailVertCount, h.detailTriCount, h.bvNodeCount,  h.offMeshConCount};
  const size_t item_sizes[] = {3 * sizeof(float), sizeof(dtPoly),
                               sizeof(dtLink),    sizeof(dtPolyDetail),
                               3 * sizeof(float), 4,
                               sizeof(dtBVNode),  sizeof(dtOffMeshConnection)};
  const char* names[] = {"vertCount",       "polyCount",      "maxLinkCount", "detailMeshCount",
                         "detailVertCount", "detailTriCount", "bvNodeCount",  "offMeshConCount"};
  const unsigned char* starts[8];
  size_t offset = Align4(sizeof(dtMeshHeader));
  for (int i = 0; i < 8; ++i) {
    // Counts are 32-bit ints, items at most 36 bytes: the products cannot overflow 64 bits.
    if (counts[i] < 0) return std::string(names[i]) + " is negative";
    starts[i] = data + offset;
    offset += Align4(static_cast<size_t>(counts[i]) * item_sizes[i]);
    if (offset > size) {
      return std::string(names[i]) + " " + std::to_string(counts[i]) +
             " does not fit in the tile's " + std::to_string(size) + " bytes";
    }
  }
  a->verts = reinterpret_cast<const float*>(starts[0]);
  a->polys = reinterpret_cast<const dtPoly*>(starts[1]);
  a->detail_meshes = reinterpret_cast<const dtPolyDetail*>(starts[3]);
  a->detail_verts = reinterpret_cast<const float*>(starts[4]);
  a->detail_tris = starts[5];
  a->bv_nodes = reinterpret_cast<const dtBVNode*>(starts[6]);
  a->off_mesh = reinterpret_cast<const dtOffMeshConnection*>(starts[7]);
  return "";
}

std::string HeaderProblem(const dtMeshHeader& h) {
  const float floats[] = {h.walkableHeight, h.walkableRadius, h.walkableClimb, h.bvQuantFactor,
                          h.bmin[0],        h.bmin[1],        h.bmin[2],       h.bmax[0],
                          h.bmax[1],        h.bmax[2]};
  if (!AllFinite(floats, sizeof(floats) / sizeof(floats[0]))) return "non-finite header value";
  for (int k = 0; k < 3; ++k) {
    if (!(h.bmin[k] <= h.bmax[k])) return "bounds: bmin > bmax";
    if (std::fabs(h.bmin[k]) > kMaxCoordinateM || std::fabs(h.bmax[k]) > kMaxCoordinateM) {
      return "bounds beyond 1e6 m";
    }
    // Detour quantises query boxes to unsigned short with this factor.
    if (h.bvNodeCount > 0 &&
        !(h.bvQuantFactor >= 0 && double{h.bvQuantFactor} * (h.bmax[k] - h.bmin[k]) <= 65535)) {
      return "bvQuantFactor does not fit the tile bounds";
    }
  }
  // addTile writes the free list's last entry, links[maxLinkCount - 1].
  if (h.maxLinkCount < 1) return "maxLinkCount must be >= 1";
  return "";
}

std::string DetailProblem(const dtMeshHeader& h, const TileArrays& a, const dtPoly& poly,
                          int poly_index) {
  if (poly_index >= h.detailMeshCount) return "no detail mesh";
  const dtPolyDetail& pd = a.detail_meshes[poly_index];
  if (int64_t{pd.vertBase} + pd.vertCount > h.detailVertCount) return "detail vertices outside";
  if (int64_t{pd.triBase} + pd.triCount > h.detailTriCount) return "detail triangles outside";
  // Detour's closest point on a polygon walks the boundary edges of its detail triangles and
  // reads through a null pointer when there is none.
  if (pd.triCount == 0) return "no detail triangles";
  bool boundary = false;
  for (int j = 0; j < pd.triCount; ++j) {
    const unsigned char* t = &a.detail_tris[(size_t{pd.triBase} + j) * 4];
    for (int k = 0; k < 3; ++k) {
      if (t[k] >= poly.vertCount + pd.vertCount) return "detail triangle vertex index outside";
      boundary |= (dtGetDetailTriEdgeFlags(t[3], k) & DT_DETAIL_EDGE_BOUNDARY) != 0;
    }
  }
  return boundary ? "" : "no detail triangle edge on the polygon's boundary";
}

std::string PolyProblem(const dtMeshHeader& h, const TileArrays& a, int i) {
  const dtPoly& poly = a.polys[i];
  const int type = poly.getType();
  if (type != DT_POLYTYPE_GROUND && type != DT_POLYTYPE_OFFMESH_CONNECTION) return "bad type";
  const bool off_mesh = type == DT_POLYTYPE_OFFMESH_CONNECTION;
  if (off_mesh ? poly.vertCount != 2
               : (poly.vertCount < 3 || poly.vertCount > DT_VERTS_PER_POLYGON)) {
    return "vertex count " + std::to_string(poly.vertCount);
  }
  for (int j = 0; j < poly.vertCount; ++j) {
    if (poly.verts[j] >= h.vertCount) return "vertex index outside";
    const unsigned short nei = poly.neis[j];
    // Internal neighbours are stored as polygon index + 1.
    if (nei != 0 && !(nei & DT_EXT_LINK) && nei > h.polyCount) return "neighbour index outside";
  }
  return off_mesh ? "" : DetailProblem(h, a, poly, i);
}

std::string BvTreeProblem(const dtMeshHeader& h, const TileArrays& a) {
  for (int n = 0; n < h.bvNodeCount; ++n) {
    const int i = a.bv_nodes[n].i;
    if (i >= 0 ? i >= h.polyCount : (i == INT32_MIN || n - int64_t{i} > h.bvNodeCount)) {
      return "bounding-volume node " + std::to_string(n) + " points outside";
    }
  }
  return "";
}

std::string OffMeshProblem(const dtMeshHeader& h, const TileArrays& a) {
  for (int c = 0; c < h.offMeshConCount; ++c) {
    const dtOffMeshConnection& con = a.off_mesh[c];
    if (!AllFinite(con.pos, 6) || !std::isfinite(con.rad)) return "non-finite off-mesh link";
    if (con.poly >= h.polyCount || a.polys[con.poly].getType() != DT_POLYTYPE_OFFMESH_CONNECTION) {
      return "off-mesh link " + std::to_string(c) + " names no off-mesh polygon";
    }
  }
  return "";
}

}  // namespace

std::string NavMeshParamsProblem(const dtNavMeshParams& p) {
  if (!AllFinite(p.orig, 3) || !std::isfinite(p.tileWidth) || !std::isfinite(p.tileHeight)) {
    return "non-finite origin or tile size";
  }
  if (!(p.tileWidth > 0 && p.tileHeight > 0)) return "tile size must be positive";
  if (p.maxTiles < 1 || p.maxPolys < 1) return "maxTiles and maxPolys must be >= 1";
  // dtNavMesh::init allocates maxTiles tile slots before it checks that tile and polygon
  // indices fit its 32-bit references (at least 10 bits must remain for the salt).
  if (Log2Ceil(p.maxTiles) + Log2Ceil(p.maxPolys) > 22) {
    return "maxTiles x maxPolys do not fit 32-bit polygon references";
  }
  if (p.maxTiles > kMaxTiles) {
    return "maxTiles " + std::to_string(p.maxTiles) + " exceeds " + std::to_string(kMaxTiles);
  }
  return "";
}

std::string TileDataProblem(const unsigned char* data, size_t size) {
  if (size < sizeof(dtMeshHeader)) return "shorter than a Detour tile header";
  const dtMeshHeader& h = *reinterpret_cast<const dtMeshHeader*>(data);
  if (h.magic != DT_NAVMESH_MAGIC || h.version != DT_NAVMESH_VERSION) return "";  // Detour's
  TileArrays a;
  std::string problem = LocateArrays(data, size, h, &a);
  if (problem.empty()) problem = HeaderProblem(h);
  if (!problem.empty()) return problem;
  if (!AllFinite(a.verts, 3 * size_t(h.vertCount)) ||
      !AllFinite(a.detail_verts, 3 * size_t(h.detailVertCount))) {
    return "non-finite vertex";
  }
  const int64_t outside_vert = FirstVertexOutside(h, a.verts, size_t(h.vertCount));
  if (outside_vert >= 0)
    return "vertex " + std::to_string(outside_vert) + " outside the tile bounds";
  const int64_t outside_detail = FirstVertexOutside(h, a.detail_verts, size_t(h.detailVertCount));
  if (outside_detail >= 0) {
    return "detail vertex " + std::to_string(outside_detail) + " outside the tile bounds";
  }
  for (int i = 0; i < h.polyCount; ++i) {
    problem = PolyProblem(h, a, i);
    if (!problem.empty()) return "polygon " + std::to_string(i) + ": " + problem;
  }
  problem = BvTreeProblem(h, a);
  return problem.empty() ? OffMeshProblem(h, a) : problem;
}

}  // namespace navmesh_internal
}  // namespace safevln
