// Matterport-like navigation graphs for generated scenes: viewpoints on the largest navmesh
// island (one in every doorway, at least one per room, the rest Poisson-disk filled with a
// minimum spacing) and edges between viewpoints that see each other and that an agent can walk
// straight between. Furniture (table legs, chairs) cuts many straight lines, so candidates that
// join two disconnected parts are added afterwards with a smaller spacing (connectors), then
// remaining parts are bridged along the navmesh shortest path (corners pushed off obstacles).
//
// Height convention (same as the real connectivity files, see nav_graph.h): a viewpoint's
// position is the camera centre, `camera_height_m` above its navmesh floor point; the default
// 1.385 m is the median camera-above-reference-path offset measured on the real Matterport
// graphs, so "camera - 1.385 m" recovers the floor for both real and generated graphs. The
// `height` field holds the exact camera height above the floor.
#pragma once

#include <vector>

#include "safevln/core/rng.h"
#include "safevln/data/nav_graph.h"
#include "safevln/data/scene_semantics.h"
#include "safevln/navmesh/navmesh.h"
#include "safevln/render/ray_scene.h"

namespace safevln {

struct NavGraphBuildConfig {
  float min_spacing_m = 1.5f;        // Poisson-disk radius (horizontal)
  float connector_spacing_m = 1.0f;  // closest spacing of viewpoints added to join components
  float max_edge_m = 3.0f;           // longest edge (horizontal)
  float max_bridge_m = 10.0f;        // components this close (geodesic) get a bridge chain
  float max_visible_m = 8.0f;        // `visible` is tested up to this distance
  float camera_height_m = 1.385f;    // camera centre above the floor point
  float min_clearance_m = 0.25f;     // preferred distance of a viewpoint from the navmesh edge
  float candidates_per_m2 = 15.0f;   // dart-throwing candidates per m2 of the island
  float step_m = 0.25f;              // edges are also walked in non-sliding hops of this length
  float reach_tolerance_m = 0.01f;   // TryStep (and every hop) must end this close to the target
  float max_detour_ratio = 1.05f;    // geodesic <= ratio * straight distance + 5 cm
  // Throws ConfigError naming the field.
  void Validate() const;
};

struct GeneratedNavGraph {
  NavGraph graph;              // camera positions; unobstructed edges are symmetric
  std::vector<Vec3f> floor;    // navmesh point under each viewpoint (the reference-path point)
  std::vector<int> room;       // SceneSemantics room id of each viewpoint, -1 in a doorway
  std::vector<bool> doorway;   // viewpoint was placed in a doorway
  std::vector<int> component;  // connected component over unobstructed edges, 0 = largest
};

// Builds the graph on island 0 of `navmesh`; `scene` is the ray scene of the same mesh.
GeneratedNavGraph BuildNavGraph(const NavMesh& navmesh, const RayScene& scene,
                                const SceneSemantics& semantics, const NavGraphBuildConfig& config,
                                Rng& rng);

// A straight walk from a to b in non-sliding TryStep hops of at most `step_m` (the agent's
// forward step): every hop ends within `tolerance_m` of its target on the segment.
bool SteppedStraightMove(const NavMesh& navmesh, const Vec3f& a, const Vec3f& b, float step_m,
                         float tolerance_m);
// The edge test used by BuildNavGraph, in both directions: one TryStep(a, b, false) ends within
// reach_tolerance_m of b, so does the stepped walk (SteppedStraightMove), and the geodesic is
// at most max_detour_ratio * |a - b| + 5 cm.
bool StraightlyConnected(const NavMesh& navmesh, const Vec3f& a, const Vec3f& b,
                         const NavGraphBuildConfig& config);
// No geometry between the two camera centres (back faces count).
bool CamerasSeeEachOther(const RayScene& scene, const Vec3f& cam_a, const Vec3f& cam_b);

// Dijkstra over unobstructed edges weighted by Euclidean length: predecessor of each viewpoint
// on a shortest path from `source` (-1 for the source and for unreachable viewpoints).
std::vector<int> ShortestPathTree(const NavGraph& graph, int source, std::vector<double>* dist);
// Viewpoint indices from `source` to `target` (both included); empty when unreachable.
std::vector<int> TracePath(const std::vector<int>& pred, int source, int target);

}  // namespace safevln
