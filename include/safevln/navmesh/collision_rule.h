// The Habitat / VLN-CE collision rule for one MOVE_FORWARD step (references.md section 2).
#pragma once

#include "safevln/core/math.h"

namespace safevln {

// True when the navmesh filter shortened the step: |f - p|^2 + 1e-5 < |e - p|^2 with squared
// 3-D lengths, p = start, e = intended end, f = actual end. Any slide along a wall counts.
// Computed in float like the reference simulator; NaN inputs give false.
inline bool StepCollided(const Vec3f& start, const Vec3f& intended_end, const Vec3f& actual_end) {
  constexpr float kSlack = 1e-5f;
  return (actual_end - start).squaredNorm() + kSlack < (intended_end - start).squaredNorm();
}

}  // namespace safevln
