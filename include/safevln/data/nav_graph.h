// Matterport3D connectivity graphs (<scan>_connectivity.json of Matterport3DSimulator): a JSON
// array with one object per viewpoint {image_id, pose[16], included, visible[N], unobstructed[N],
// height}. pose is a row-major 4x4 camera-to-world matrix in the z-up Matterport frame; its
// translation column (pose[3], pose[7], pose[11]) is the camera centre.
//
// Heights, measured on zsNo4HB9uLZ against the R2R-CE val_unseen reference paths (1755 points,
// tests/data/nav_graph_test.cc): a viewpoint's camera sits 1.327-1.402 m (median 1.385 m) above
// the reference-path point of that viewpoint, which lies on the navmesh at floor level; the
// file's `height` field (~1.55 m, "estimated height above the floor") does not give that floor:
// camera z - height misses the path y by -0.23..+0.42 m. Positions here stay at camera height;
// compare horizontally (NearestViewpoint) or subtract a measured offset.
#pragma once

#include <array>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "safevln/core/math.h"

namespace safevln {

struct Viewpoint {
  std::string image_id;
  Vec3f position = Vec3f::Zero();  // camera centre, Habitat frame (MatterportToHabitat)
  bool included = true;
  std::vector<int> unobstructed;  // ascending indices of viewpoints reachable from this one
  std::vector<int> visible;       // ascending indices of viewpoints visible from this one
  std::optional<double> height;   // the file's "height" (camera above floor), when present
  // Original Matterport pose (row-major, z-up). The writer takes its rotation and replaces its
  // translation by `position` whenever the two disagree.
  std::array<double, 16> pose = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

  bool operator==(const Viewpoint& o) const;
};

struct NavGraph {
  std::vector<Viewpoint> viewpoints;

  int size() const { return static_cast<int>(viewpoints.size()); }
  // Index of the viewpoint with `image_id`, or nullopt.
  std::optional<int> Find(const std::string& image_id) const;
  // Number of undirected unobstructed edges (each listed from both ends in the files).
  int NumUnobstructedEdges() const;
};

// Habitat (y-up) -> Matterport (z-up), the inverse of MatterportToHabitat.
inline Vec3f HabitatToMatterport(const Vec3f& h) { return Vec3f(h.x(), -h.z(), h.y()); }

// Throws InputError naming the file, the viewpoint and the field on any schema problem
// (pose not 16 finite numbers, visible/unobstructed not N booleans, ...).
NavGraph ReadNavGraph(const std::string& path);
NavGraph NavGraphFromJson(const nlohmann::json& doc, const std::string& file);

// Same layout and key order as Matterport3DSimulator (compact JSON), deterministic bytes.
std::string NavGraphToText(const NavGraph& graph);
void WriteNavGraph(const std::string& path, const NavGraph& graph);

// Viewpoint whose position is horizontally (x, z) closest to `p`, if within `max_horizontal`.
std::optional<int> NearestViewpoint(const NavGraph& graph, const Vec3f& p, float max_horizontal);

}  // namespace safevln
