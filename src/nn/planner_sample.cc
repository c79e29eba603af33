// PlannerSample checks and the binary sample file.
#include "safevln/nn/planner_sample.h"

#include <cstring>

#include "safevln/core/byte_io.h"
#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"

namespace safevln {
namespace {

constexpr char kMagic[8] = {'S', 'V', 'P', 'L', 'S', 'M', 'P', '1'};

}  // namespace

void PlannerSample::CheckConsistent() const {
  const size_t n = step_ids.size();
  SAFEVLN_CHECK(node_embeddings.size() == n);
  SAFEVLN_CHECK(position_features.size() == n);
  SAFEVLN_CHECK(selectable.size() == n);
  SAFEVLN_CHECK(pair_distances.size() == n * n);
  SAFEVLN_CHECK(best < static_cast<int>(n) && second < static_cast<int>(n));
}

std::vector<int> TrimTokens(const std::vector<int>& tokens, int max_tokens) {
  size_t end = tokens.size();
  while (end > 0 && tokens[end - 1] == 0) --end;
  end = std::min(end, static_cast<size_t>(std::max(0, max_tokens)));
  return std::vector<int>(tokens.begin(), tokens.begin() + static_cast<long>(end));
}

std::string EncodePlannerSamples(const std::vector<PlannerSample>& samples) {
  ByteWriter w;
  w.Raw(kMagic, sizeof(kMagic));
  w.Put(static_cast<uint64_t>(samples.size()));
  for (const PlannerSample& s : samples) {
    s.CheckConsistent();
    w.Put(static_cast<uint32_t>(s.num_nodes()));
    for (const auto& e : s.node_embeddings) w.Vec(e);
    for (const auto& f : s.position_features) w.Put(f);
    w.Vec(s.step_ids);
    w.Vec(s.selectable);
    w.Vec(s.pair_distances);
    w.Vec(s.tokens);
    w.Put(static_cast<int32_t>(s.best));
    w.Put(static_cast<int32_t>(s.second));
  }
  return w.bytes();
}

void SavePlannerSamples(const std::string& path, const std::vector<PlannerSample>& samples) {
  WriteFileAtomic(path, EncodePlannerSamples(samples));
}

std::vector<PlannerSample> LoadPlannerSamples(const std::string& path) {
  return DecodePlannerSamples(ReadFileBytes(path), path);
}

std::vector<PlannerSample> DecodePlannerSamples(const std::string& bytes, const std::string& path) {
  if (bytes.size() < 16 || std::memcmp(bytes.data(), kMagic, 8) != 0) {
    ThrowInput(path, "magic", "not a safevln planner sample file");
  }
  ByteReader r(bytes, path, "samples");
  char magic[sizeof(kMagic)];
  r.Raw(magic, sizeof(magic));
  const uint64_t count = r.Get<uint64_t>();
  std::vector<PlannerSample> out;
  out.reserve(static_cast<size_t>(std::min<uint64_t>(count, 1u << 24)));
  for (uint64_t k = 0; k < count; ++k) {
    PlannerSample s;
    const uint32_t n = r.Get<uint32_t>();
    s.node_embeddings.resize(n);
    for (auto& e : s.node_embeddings) e = r.Vec<float>();
    s.position_features.resize(n);
    for (auto& f : s.position_features) f = r.Get<std::array<float, kPlannerPositionFeatures>>();
    s.step_ids = r.Vec<int>();
    s.selectable = r.Vec<uint8_t>();
    s.pair_distances = r.Vec<float>();
    s.tokens = r.Vec<int>();
    s.best = r.Get<int32_t>();
    s.second = r.Get<int32_t>();
    if (s.step_ids.size() != n || s.selectable.size() != n ||
        s.pair_distances.size() != static_cast<size_t>(n) * n || s.best >= static_cast<int>(n) ||
        s.second >= static_cast<int>(n)) {
      ThrowInput(path, "samples", "inconsistent sample " + std::to_string(k));
    }
    out.push_back(std::move(s));
  }
  if (!r.AtEnd()) ThrowInput(path, "samples", "trailing bytes");
  return out;
}

}  // namespace safevln
