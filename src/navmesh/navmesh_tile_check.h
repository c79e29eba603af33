// Internal: validation of .navmesh contents before Detour sees them. Detour trusts its input
// completely (dtNavMesh::addTile derives every array pointer from the counts in the tile
// header and later indexes them with the stored polygon, vertex and node indices), so one
// damaged byte in a file would otherwise be an out-of-bounds read or write.
#pragma once

#include <DetourNavMesh.h>

#include <cstddef>
#include <string>

namespace safevln {
namespace navmesh_internal {

// "" when `params` describe a tile grid Detour can query (finite origin, positive finite tile
// size, at least one tile and polygon, references that fit 32 bits, at most 65536 tiles),
// else what is wrong.
std::string NavMeshParamsProblem(const dtNavMeshParams& params);

// "" when `size` bytes of Detour tile data (dtMeshHeader and the arrays behind it) are
// consistent: the arrays fit in `size`, every index points inside its array, every float is
// finite. Else what is wrong, in words. Magic and version are left to Detour's own checks.
std::string TileDataProblem(const unsigned char* data, size_t size);

}  // namespace navmesh_internal
}  // namespace safevln
