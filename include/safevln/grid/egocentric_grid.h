// Egocentric occupancy grid projected from a depth panorama: the local map of the "ETPNav w/
// JPS" baseline (a 50 x 50 grid around the agent, references.md section 9).
//
// Frame (the OccupancyGrid's metric frame is this 2-D egocentric frame, not the world):
//   local x = metres to the agent's RIGHT, local y = metres FORWARD (along its heading), origin
//   at the agent's feet. Grid column x grows to the right, row y grows forward (row 0 is the
//   farthest BEHIND the agent, the last row the farthest ahead). The grid is centred on the
//   agent: origin() = (-size * cell / 2, -size * cell / 2), so the agent stands at the centre
//   (a cell corner for even sizes) and its cell is AgentCell() = (size / 2, size / 2).
//   World (Habitat: y up, -z forward, yaw CCW) <-> local: see WorldToEgocentric.
//
// Cells: a depth pixel is back-projected to a 3-D point; it is an obstacle point when its
// height above the agent's floor h satisfies max_climb_m < h < agent_height_m (lower points
// are floor or steps the agent can climb, higher ones pass over its head). A cell holding an
// obstacle point is raw-blocked. Raw cells are inflated by r = agent_radius_m +
// inflation_margin_m: a cell is blocked when the distance from its centre to the square of some
// raw cell is <= r (conservative: never less than the true inflation of the seen points).
// Cells no depth pixel observed (behind obstacles, outside the field of view, out of range) are
// UNKNOWN and treated as FREE, like the reference JPS baseline: the local planner is optimistic
// and replanning corrects it as new views arrive.
#pragma once

#include <cstdint>
#include <vector>

#include "safevln/core/image.h"
#include "safevln/core/math.h"
#include "safevln/grid/occupancy_grid.h"
#include "safevln/sensors/depth_lidar.h"

namespace safevln {

struct EgocentricGridConfig {
  int size_cells = 50;          // the grid is size_cells x size_cells
  double cell_size_m = 0.125;   // 50 x 0.125 m covers +-3.125 m
  float max_climb_m = 0.2f;     // points up to this height above the floor are walkable
  float agent_height_m = 1.5f;  // points at or above this height pass over the agent
  float agent_radius_m = 0.1f;
  float inflation_margin_m = 0.0f;  // extra clearance added to the radius
  float max_depth_m = 10.0f;        // depth value 1 = this many metres (values are z / max_depth)
  int pixel_stride = 1;             // use every n-th pixel in both image directions
  void Validate() const;            // throws ConfigError
};

// Egocentric coordinates (right, forward) of world point `p` for an agent at `agent_pos` with
// yaw `agent_yaw_rad`: with t = yaw, d = p - agent_pos,
//   right = d.x cos t - d.z sin t,  forward = -d.x sin t - d.z cos t.
Vec2f WorldToEgocentric(const Vec3f& agent_pos, float agent_yaw_rad, const Vec3f& p);
// Inverse of WorldToEgocentric; the returned point has the agent's height y.
Vec3f EgocentricToWorld(const Vec3f& agent_pos, float agent_yaw_rad, const Vec2f& local);

// Bound to one panorama layout and image size: precomputes the per-column and per-row
// back-projection factors, so a build only reads depth (no trigonometry per pixel).
class EgocentricGridBuilder {
 public:
  // geometry.camera_height_m must be the height of the cameras above the agent's floor.
  EgocentricGridBuilder(const PanoramaGeometry& geometry, int width, int height,
                        const EgocentricGridConfig& config = {});

  // Builds the inflated grid into *grid (its storage is reused when the shape matches). When
  // `raw` is given it receives the obstacle cells before inflation.
  void Build(const std::vector<ImageF>& depth_views, OccupancyGrid* grid,
             OccupancyGrid* raw = nullptr) const;
  OccupancyGrid Build(const std::vector<ImageF>& depth_views) const;

  // An empty (all free) grid with this builder's size and frame.
  OccupancyGrid EmptyGrid() const;
  Cell AgentCell() const { return {config_.size_cells / 2, config_.size_cells / 2}; }
  const EgocentricGridConfig& config() const { return config_; }
  // Cell offsets (dx, dy) blocked around each raw cell by the inflation (includes (0, 0)).
  const std::vector<Cell>& inflation_kernel() const { return kernel_; }

 private:
  void MarkRaw(const std::vector<ImageF>& depth_views, std::vector<uint8_t>* raw) const;

  EgocentricGridConfig config_;
  int width_, height_, num_views_;
  float camera_height_m_;
  // Per view and column: local (right, forward) per metre of z-depth.
  std::vector<float> right_per_z_, forward_per_z_;
  // Per row: height above the camera per metre of z-depth.
  std::vector<float> up_per_z_;
  std::vector<Cell> kernel_;
};

}  // namespace safevln
