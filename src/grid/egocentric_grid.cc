#include "safevln/grid/egocentric_grid.h"

#include <algorithm>
#include <cmath>

#include "safevln/core/check.h"
#include "safevln/core/error.h"

namespace safevln {
namespace {

// Cell offsets whose square lies within `radius_cells` of the centre of cell (0, 0).
std::vector<Cell> InflationKernel(double radius_cells) {
  const int reach = static_cast<int>(std::ceil(radius_cells + 0.5));
  std::vector<Cell> kernel;
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const double gx = std::max(std::abs(dx) - 0.5, 0.0);
      const double gy = std::max(std::abs(dy) - 0.5, 0.0);
      if (gx * gx + gy * gy <= radius_cells * radius_cells + 1e-12) kernel.push_back({dx, dy});
    }
  }
  return kernel;
}

}  // namespace

void EgocentricGridConfig::Validate() const {
  if (size_cells < 2) throw ConfigError("egocentric_grid.size_cells", "must be >= 2");
  if (!(cell_size_m > 0.0)) throw ConfigError("egocentric_grid.cell_size_m", "must be > 0");
  if (!(max_climb_m >= 0.0f)) throw ConfigError("egocentric_grid.max_climb_m", "must be >= 0");
  if (!(agent_height_m > max_climb_m)) {
    throw ConfigError("egocentric_grid.agent_height_m", "must be > max_climb_m");
  }
  if (!(agent_radius_m >= 0.0f)) {
    throw ConfigError("egocentric_grid.agent_radius_m", "must be >= 0");
  }
  if (!(inflation_margin_m >= 0.0f)) {
    throw ConfigError("egocentric_grid.inflation_margin_m", "must be >= 0");
  }
  if (!(max_depth_m > 0.0f)) throw ConfigError("egocentric_grid.max_depth_m", "must be > 0");
  if (pixel_stride < 1) throw ConfigError("egocentric_grid.pixel_stride", "must be >= 1");
}

Vec2f WorldToEgocentric(const Vec3f& agent_pos, float agent_yaw_rad, const Vec3f& p) {
  const float c = std::cos(agent_yaw_rad), s = std::sin(agent_yaw_rad);
  const float dx = p.x() - agent_pos.x(), dz = p.z() - agent_pos.z();
  return Vec2f(dx * c - dz * s, -dx * s - dz * c);
}

Vec3f EgocentricToWorld(const Vec3f& agent_pos, float agent_yaw_rad, const Vec2f& local) {
  const float c = std::cos(agent_yaw_rad), s = std::sin(agent_yaw_rad);
  const float r = local.x(), f = local.y();
  return Vec3f(agent_pos.x() + r * c - f * s, agent_pos.y(), agent_pos.z() - r * s - f * c);
}

EgocentricGridBuilder::EgocentricGridBuilder(const PanoramaGeometry& geometry, int width,
                                             int height, const EgocentricGridConfig& config)
    : config_(config),
      width_(width),
      height_(height),
      num_views_(static_cast<int>(geometry.view_yaw_rad.size())),
      camera_height_m_(geometry.camera_height_m) {
  geometry.Validate();
  config_.Validate();
  SAFEVLN_CHECK(width > 0 && height > 0);
  // Same intrinsics as the renderer and the LiDAR: fx = fy = (W/2) / tan(hfov/2), principal
  // point at the image centre, pixel centres at (u + 0.5, v + 0.5).
  const float f = 0.5f * static_cast<float>(width) / std::tan(0.5f * geometry.hfov_rad);
  const float cx = 0.5f * static_cast<float>(width), cy = 0.5f * static_cast<float>(height);
  right_per_z_.resize(static_cast<size_t>(num_views_) * width);
  forward_per_z_.resize(right_per_z_.size());
  for (int i = 0; i < num_views_; ++i) {
    const float ca = std::cos(geometry.view_yaw_rad[i]), sa = std::sin(geometry.view_yaw_rad[i]);
    for (int u = 0; u < width; ++u) {
      const float xn = (static_cast<float>(u) + 0.5f - cx) / f;
      right_per_z_[static_cast<size_t>(i) * width + u] = xn * ca - sa;
      forward_per_z_[static_cast<size_t>(i) * width + u] = xn * sa + ca;
    }
  }
  up_per_z_.resize(height);
  for (int v = 0; v < height; ++v) up_per_z_[v] = (cy - (static_cast<float>(v) + 0.5f)) / f;
  kernel_ =
      InflationKernel((config_.agent_radius_m + config_.inflation_margin_m) / config_.cell_size_m);
}

OccupancyGrid EgocentricGridBuilder::EmptyGrid() const {
  const int n = config_.size_cells;
  const float half = static_cast<float>(0.5 * n * config_.cell_size_m);
  return OccupancyGrid(n, n, config_.cell_size_m, Vec2f(-half, -half));
}

void EgocentricGridBuilder::MarkRaw(const std::vector<ImageF>& depth_views,
                                    std::vector<uint8_t>* raw) const {
  const int n = config_.size_cells;
  const float inv_cell = static_cast<float>(1.0 / config_.cell_size_m);
  const float half_cells = 0.5f * static_cast<float>(n);
  // Heights relative to the camera: obstacle band (max_climb, agent_height) above the floor.
  const float lo = config_.max_climb_m - camera_height_m_;
  const float hi = config_.agent_height_m - camera_height_m_;
  const int step = config_.pixel_stride;
  // No point farther than the grid's corner (in z-depth, which never exceeds the horizontal
  // distance) can land in the grid.
  const float z_grid = static_cast<float>(0.5 * n * config_.cell_size_m * std::sqrt(2.0)) + 1e-3f;
  for (int v = 0; v < height_; v += step) {
    // The band lo < up * z < hi as an interval of normalised depth for this row, so that
    // floor and ceiling pixels are rejected with two compares.
    float zlo = 0.0f, zhi = z_grid;
    const float up = up_per_z_[v];
    if (up > 0.0f) {
      zhi = std::min(zhi, hi / up);
      zlo = std::max(zlo, lo / up);
    } else if (up < 0.0f) {
      zhi = std::min(zhi, lo / up);
      zlo = std::max(zlo, hi / up);
    } else if (!(lo < 0.0f && hi > 0.0f)) {
      continue;
    }
    if (!(zlo < zhi)) continue;
    const float dlo = zlo / config_.max_depth_m, dhi = zhi / config_.max_depth_m;
    for (int i = 0; i < num_views_; ++i) {
      const float* right = &right_per_z_[static_cast<size_t>(i) * width_];
      const float* forward = &forward_per_z_[static_cast<size_t>(i) * width_];
      const float* row = &depth_views[i].at(0, v);
      for (int u = 0; u < width_; u += step) {
        const float d = row[u];
        if (!(d > dlo && d < dhi)) continue;  // also rejects misses (0)
        const float z = d * config_.max_depth_m;
        // Cell coordinates measured from the grid corner, in cells.
        const float gx = right[u] * z * inv_cell + half_cells;
        const float gy = forward[u] * z * inv_cell + half_cells;
        if (!(gx >= 0.0f && gy >= 0.0f && gx < static_cast<float>(n) &&
              gy < static_cast<float>(n))) {
          continue;
        }
        (*raw)[static_cast<size_t>(gy) * n + static_cast<size_t>(gx)] = 1;
      }
    }
  }
}

void EgocentricGridBuilder::Build(const std::vector<ImageF>& depth_views, OccupancyGrid* grid,
                                  OccupancyGrid* raw) const {
  SAFEVLN_CHECK(static_cast<int>(depth_views.size()) == num_views_);
  for (const ImageF& img : depth_views) {
    SAFEVLN_CHECK(img.width == width_ && img.height == height_ && img.channels == 1);
  }
  const int n = config_.size_cells;
  std::vector<uint8_t> raw_cells(static_cast<size_t>(n) * n, 0);
  MarkRaw(depth_views, &raw_cells);
  if (grid->width() != n || grid->height() != n || grid->cell_size() != config_.cell_size_m) {
    *grid = EmptyGrid();
  } else {
    grid->Fill(false);
  }
  if (raw != nullptr) *raw = OccupancyGrid(n, n, raw_cells, grid->cell_size(), grid->origin());
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      if (!raw_cells[static_cast<size_t>(y) * n + x]) continue;
      for (const Cell& k : kernel_) {
        if (grid->InBounds(x + k.x, y + k.y)) grid->SetBlocked(x + k.x, y + k.y);
      }
    }
  }
}

OccupancyGrid EgocentricGridBuilder::Build(const std::vector<ImageF>& depth_views) const {
  OccupancyGrid grid = EmptyGrid();
  Build(depth_views, &grid);
  return grid;
}

}  // namespace safevln
