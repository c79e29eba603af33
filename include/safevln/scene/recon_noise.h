// Reconstruction-noise model: makes a clean synthetic scene look like a scanned mesh (as the
// Matterport3D reconstructions the R2R-CE baselines were trained on): holes in walls and
// furniture, small holes in floors, per-vertex jitter, thin parts (chair legs, lamp poles)
// missing, and small fragments floating in free space. Deterministic for an Rng state.
//
// Order of the stages (each has its own Rng sub-stream, so changing one knob does not reshuffle
// the others): thin parts -> tessellation -> holes -> jitter -> fragments.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "safevln/core/rng.h"
#include "safevln/scene/mesh.h"

namespace safevln {

enum class ReconNoiseLevel { kNone, kLow, kMedium, kHigh };

// "none", "low", "medium", "high"; throws ConfigError(field "recon_noise.level").
ReconNoiseLevel ParseReconNoiseLevel(const std::string& name);
const char* ReconNoiseLevelName(ReconNoiseLevel level);

// Every knob defaults to "off"; ForLevel() gives the presets.
struct ReconNoiseConfig {
  // Triangles with an edge longer than this are split uniformly (n x n) first, so that holes and
  // jitter act at scan resolution instead of on 10 m wall quads. 0 = no tessellation.
  // Neighbours split into different n leave T-junctions, which jitter opens into cracks of about
  // jitter_sigma_m, much as in real scans.
  float max_edge_m = 0.0f;

  // Holes: patches (spheres around random surface points, radius uniform in [min, max]) remove
  // the triangles whose centroid they contain until this fraction of the non-floor area is
  // gone (a patch may go through both faces of a thin wall).
  float hole_fraction = 0.0f;
  float hole_radius_min_m = 0.1f;
  float hole_radius_max_m = 0.4f;
  // Small holes in floor-class triangles (fraction of the floor area); radius uniform in
  // [0.5, 1] x floor_hole_radius_max_m, below an agent's footprint by default.
  float floor_hole_fraction = 0.0f;
  float floor_hole_radius_max_m = 0.08f;
  std::vector<std::string> floor_classes = {"floor"};

  // Isotropic Gaussian displacement (per axis) of every vertex; coincident vertices (the same
  // position, also across separate primitives) move together so that no new cracks appear.
  float jitter_sigma_m = 0.0f;

  // Connected parts (triangles sharing vertex indices) whose bounding box is thin in two
  // dimensions (second smallest extent < thin_max_width_m: legs, poles, rods) are removed with
  // this probability each. Parts containing floor-class triangles are kept.
  float thin_drop_probability = 0.0f;
  float thin_max_width_m = 0.06f;

  // Floating fragments (small boxes or single triangles, class "fragment") per 100 m2 of floor,
  // placed at fragment_height above a random floor point where they touch nothing.
  float fragments_per_100m2 = 0.0f;
  float fragment_size_min_m = 0.03f;
  float fragment_size_max_m = 0.25f;
  float fragment_height_min_m = 0.2f;
  float fragment_height_max_m = 2.0f;

  // Presets: kNone = identity; kLow / kMedium / kHigh scale every knob (see recon_noise.cc).
  static ReconNoiseConfig ForLevel(ReconNoiseLevel level);
  // True when ApplyReconstructionNoise returns its input unchanged.
  bool IsIdentity() const;
  // Throws ConfigError naming the first out-of-range field.
  void Validate() const;
};

struct ReconNoiseStats {
  size_t triangles_in = 0;
  size_t triangles_tessellated = 0;  // after tessellation (and thin-part removal)
  size_t triangles_out = 0;
  size_t thin_parts_removed = 0;
  size_t thin_triangles_removed = 0;  // counted before tessellation
  size_t hole_patches = 0;
  double hole_area_m2 = 0;          // removed non-floor area
  double hole_eligible_area_m2 = 0;  // non-floor area before holes
  double floor_hole_area_m2 = 0;
  double floor_area_m2 = 0;
  size_t fragments = 0;
};

// Returns the noisy copy of `mesh`. Kept triangles keep their labels and materials; fragments get
// class "fragment", material "fragment" and new instance ids. With an identity config the output
// equals the input (and `rng` is not advanced).
Mesh ApplyReconstructionNoise(const Mesh& mesh, const ReconNoiseConfig& config, Rng& rng,
                              ReconNoiseStats* stats = nullptr);

}  // namespace safevln
