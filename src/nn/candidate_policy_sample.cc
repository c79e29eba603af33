// CandidateStepSample checks and the binary episode file.
#include "safevln/nn/candidate_policy_sample.h"

#include <cmath>
#include <cstring>

#include "safevln/core/byte_io.h"
#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"

namespace safevln {
namespace {

constexpr char kMagicV1[8] = {'S', 'V', 'C', 'P', 'E', 'P', 'S', '1'};
constexpr char kMagic[8] = {'S', 'V', 'C', 'P', 'E', 'P', 'S', '2'};

bool Consistent(const CandidateStepSample& s) {
  const size_t k = s.candidate_features.size();
  if (s.candidate_geometry.size() != k || s.label < -1 || s.label > static_cast<int>(k) ||
      s.patch_xz.size() != s.patch_features.size()) {
    return false;
  }
  for (const auto& f : s.candidate_features) {
    if (f.size() != s.candidate_features.front().size()) return false;
  }
  return true;
}

}  // namespace

void CandidateStepSample::CheckConsistent() const { SAFEVLN_CHECK(Consistent(*this)); }

std::array<float, kCandidateGeometry> CandidateGeometry(float rel_heading_rad, float distance_m) {
  return {std::sin(rel_heading_rad), std::cos(rel_heading_rad),
          distance_m / kCandidateDistanceScaleM, 1.0f};
}

void SaveCandidateEpisodes(const std::string& path,
                           const std::vector<CandidateEpisodeSample>& episodes) {
  ByteWriter w;
  w.Raw(kMagic, sizeof(kMagic));
  w.Put(static_cast<uint64_t>(episodes.size()));
  for (const CandidateEpisodeSample& e : episodes) {
    w.Vec(e.tokens);
    w.Put(static_cast<uint32_t>(e.steps.size()));
    for (const CandidateStepSample& s : e.steps) {
      s.CheckConsistent();
      w.Put(static_cast<uint32_t>(s.num_candidates()));
      for (const auto& f : s.candidate_features) w.Vec(f);
      for (const auto& g : s.candidate_geometry) w.Put(g);
      w.Put(s.heading);
      w.Put(static_cast<int32_t>(s.label));
      w.Put(static_cast<uint32_t>(s.patch_features.size()));
      for (const auto& f : s.patch_features) w.Vec(f);
      for (const auto& p : s.patch_xz) w.Put(p);
      w.Put(s.pose);
      w.Vec(s.view_mean);
    }
  }
  WriteFileAtomic(path, w.bytes());
}

std::vector<CandidateEpisodeSample> LoadCandidateEpisodes(const std::string& path) {
  const std::string bytes = ReadFileBytes(path);
  const bool v1 = bytes.size() >= 16 && std::memcmp(bytes.data(), kMagicV1, 8) == 0;
  if (bytes.size() < 16 || (!v1 && std::memcmp(bytes.data(), kMagic, 8) != 0)) {
    ThrowInput(path, "magic", "not a safevln candidate-policy episode file");
  }
  ByteReader r(bytes, path, "episodes");
  char magic[sizeof(kMagic)];
  r.Raw(magic, sizeof(magic));
  const uint64_t count = r.Get<uint64_t>();
  std::vector<CandidateEpisodeSample> out;
  out.reserve(static_cast<size_t>(std::min<uint64_t>(count, 1u << 20)));
  for (uint64_t e = 0; e < count; ++e) {
    CandidateEpisodeSample ep;
    ep.tokens = r.Vec<int>();
    const uint32_t steps = r.Get<uint32_t>();
    for (uint32_t t = 0; t < steps; ++t) {
      CandidateStepSample s;
      const uint32_t k = r.Get<uint32_t>();
      if (k > 64)
        ThrowInput(path, "episodes", "episode " + std::to_string(e) + ": > 64 candidates");
      s.candidate_features.resize(k);
      for (auto& f : s.candidate_features) f = r.Vec<float>();
      s.candidate_geometry.resize(k);
      for (auto& g : s.candidate_geometry) g = r.Get<std::array<float, kCandidateGeometry>>();
      s.heading = r.Get<std::array<float, 2>>();
      s.label = r.Get<int32_t>();
      if (!v1) {
        const uint32_t p = r.Get<uint32_t>();
        if (p > 100000)
          ThrowInput(path, "episodes", "episode " + std::to_string(e) + ": > 1e5 patches");
        s.patch_features.resize(p);
        for (auto& f : s.patch_features) f = r.Vec<float>();
        s.patch_xz.resize(p);
        for (auto& x : s.patch_xz) x = r.Get<std::array<float, 2>>();
        s.pose = r.Get<std::array<float, 3>>();
        s.view_mean = r.Vec<float>();
      }
      if (!Consistent(s)) {
        ThrowInput(path, "episodes",
                   "inconsistent step " + std::to_string(t) + " of episode " + std::to_string(e));
      }
      ep.steps.push_back(std::move(s));
    }
    out.push_back(std::move(ep));
  }
  if (!r.AtEnd()) ThrowInput(path, "episodes", "trailing bytes");
  return out;
}

}  // namespace safevln
