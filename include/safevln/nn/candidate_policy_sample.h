// One episode of a candidate policy (the CWP-style agent) as plain data (no torch): per
// decision step the candidates' view features and geometry, the agent's heading, and the
// teacher's label. The rollouts of `safevln train cwp` store them, so that training epochs need
// no rendering; a recurrent policy is trained on whole episodes.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace safevln {

// Candidate geometry: sin and cos of the relative heading (CCW), distance / 3 m, 1.
constexpr int kCandidateGeometry = 4;
constexpr float kCandidateDistanceScaleM = 3.0f;

struct CandidateStepSample {
  // Per candidate: the view feature of the panorama view it lies in (every one the same size).
  std::vector<std::vector<float>> candidate_features;
  std::vector<std::array<float, kCandidateGeometry>> candidate_geometry;
  // sin and cos of the agent's yaw relative to its yaw at the episode start.
  std::array<float, 2> heading{0.0f, 1.0f};
  int label = -1;  // teacher: 0 = STOP, k + 1 = candidate k; -1 = unlabelled

  // The GridMM-style policy's memory inputs (empty for the CWP-style one): this step's image
  // patches (feature and world x, z of the patch centre from the depth), the agent pose
  // (world x, z, yaw) and the mean of this step's view features.
  std::vector<std::vector<float>> patch_features;
  std::vector<std::array<float, 2>> patch_xz;
  std::array<float, 3> pose{0.0f, 0.0f, 0.0f};
  std::vector<float> view_mean;

  int num_candidates() const { return static_cast<int>(candidate_features.size()); }
  // Aborts (SAFEVLN_CHECK) when the per-candidate arrays disagree or the label is out of range.
  void CheckConsistent() const;
};

struct CandidateEpisodeSample {
  std::vector<int> tokens;  // instruction ids (trailing padding may be present)
  std::vector<CandidateStepSample> steps;
};

// The geometry entry of a candidate at relative heading `rel_heading_rad` (CCW) and distance.
std::array<float, kCandidateGeometry> CandidateGeometry(float rel_heading_rad, float distance_m);

// Compact binary file (magic "SVCPEPS2"; "SVCPEPS1" files, without the memory inputs, are
// read too), written atomically; Load throws InputError on a wrong magic, an inconsistent
// episode or a truncated file.
void SaveCandidateEpisodes(const std::string& path,
                           const std::vector<CandidateEpisodeSample>& episodes);
std::vector<CandidateEpisodeSample> LoadCandidateEpisodes(const std::string& path);

}  // namespace safevln
