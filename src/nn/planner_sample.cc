// PlannerSample checks and the binary sample file.
#include "safevln/nn/planner_sample.h"

#include <cstring>

#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"

namespace safevln {
namespace {

constexpr char kMagic[8] = {'S', 'V', 'P', 'L', 'S', 'M', 'P', '1'};

class Writer {
 public:
  template <typename T>
  void Pod(const T& v) {
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <typename T>
  void Vec(const std::vector<T>& v) {
    Pod(static_cast<uint32_t>(v.size()));
    if (!v.empty()) out_.append(reinterpret_cast<const char*>(v.data()), sizeof(T) * v.size());
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(const std::string& bytes, const std::string& path) : b_(bytes), path_(path) {}
  template <typename T>
  T Pod() {
    Need(sizeof(T));
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <typename T>
  std::vector<T> Vec() {
    const uint32_t n = Pod<uint32_t>();
    Need(sizeof(T) * n);
    std::vector<T> v(n);
    if (n) std::memcpy(v.data(), b_.data() + pos_, sizeof(T) * n);
    pos_ += sizeof(T) * n;
    return v;
  }
  size_t pos() const { return pos_; }

 private:
  void Need(size_t n) const {
    if (pos_ + n > b_.size()) ThrowInput(path_, "samples", "truncated file");
  }
  const std::string& b_;
  const std::string& path_;
  size_t pos_ = 0;
};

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

void SavePlannerSamples(const std::string& path, const std::vector<PlannerSample>& samples) {
  Writer w;
  w.bytes().append(kMagic, sizeof(kMagic));
  w.Pod(static_cast<uint64_t>(samples.size()));
  for (const PlannerSample& s : samples) {
    s.CheckConsistent();
    w.Pod(static_cast<uint32_t>(s.num_nodes()));
    for (const auto& e : s.node_embeddings) w.Vec(e);
    for (const auto& f : s.position_features) w.Pod(f);
    w.Vec(s.step_ids);
    w.Vec(s.selectable);
    w.Vec(s.pair_distances);
    w.Vec(s.tokens);
    w.Pod(static_cast<int32_t>(s.best));
    w.Pod(static_cast<int32_t>(s.second));
  }
  WriteFileAtomic(path, w.bytes());
}

std::vector<PlannerSample> LoadPlannerSamples(const std::string& path) {
  const std::string bytes = ReadFileBytes(path);
  if (bytes.size() < 16 || std::memcmp(bytes.data(), kMagic, 8) != 0) {
    ThrowInput(path, "magic", "not a safevln planner sample file");
  }
  Reader r(bytes, path);
  for (int i = 0; i < 8; ++i) r.Pod<char>();
  const uint64_t count = r.Pod<uint64_t>();
  std::vector<PlannerSample> out;
  out.reserve(static_cast<size_t>(std::min<uint64_t>(count, 1u << 24)));
  for (uint64_t k = 0; k < count; ++k) {
    PlannerSample s;
    const uint32_t n = r.Pod<uint32_t>();
    s.node_embeddings.resize(n);
    for (auto& e : s.node_embeddings) e = r.Vec<float>();
    s.position_features.resize(n);
    for (auto& f : s.position_features) f = r.Pod<std::array<float, kPlannerPositionFeatures>>();
    s.step_ids = r.Vec<int>();
    s.selectable = r.Vec<uint8_t>();
    s.pair_distances = r.Vec<float>();
    s.tokens = r.Vec<int>();
    s.best = r.Pod<int32_t>();
    s.second = r.Pod<int32_t>();
    if (s.step_ids.size() != n || s.selectable.size() != n ||
        s.pair_distances.size() != static_cast<size_t>(n) * n || s.best >= static_cast<int>(n) ||
        s.second >= static_cast<int>(n)) {
      ThrowInput(path, "samples", "inconsistent sample " + std::to_string(k));
    }
    out.push_back(std::move(s));
  }
  if (r.pos() != bytes.size()) ThrowInput(path, "samples", "trailing bytes");
  return out;
}

}  // namespace safevln
