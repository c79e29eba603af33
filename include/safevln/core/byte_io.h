// Little helpers for the project's binary files (sample buffers, caches): append plain values
// to a byte string, and read them back with bounds checks that name the file. Values are
// stored in host byte order; vectors as a uint32 count + elements, strings as a uint64 size +
// bytes.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "safevln/core/error.h"

namespace safevln {

class ByteWriter {
 public:
  template <typename T>
  void Put(const T& v) {
    Raw(&v, sizeof(T));
  }
  void Raw(const void* p, size_t n) { out_.append(static_cast<const char*>(p), n); }
  template <typename T>
  void Vec(const std::vector<T>& v) {
    Put(static_cast<uint32_t>(v.size()));
    if (!v.empty()) Raw(v.data(), sizeof(T) * v.size());
  }
  void Str(const std::string& s) {
    Put(static_cast<uint64_t>(s.size()));
    Raw(s.data(), s.size());
  }
  const std::string& bytes() const { return out_; }

 private:
  std::string out_;
};

// Reads what ByteWriter wrote from `bytes` (kept by reference). Running past the end throws
// InputError(path, field, "truncated file").
class ByteReader {
 public:
  ByteReader(const std::string& bytes, const std::string& path, const std::string& field)
      : b_(bytes), path_(path), field_(field) {}
  template <typename T>
  T Get() {
    T v;
    Raw(&v, sizeof(T));
    return v;
  }
  void Raw(void* p, size_t n) {
    Need(n);
    if (n) std::memcpy(p, b_.data() + pos_, n);
    pos_ += n;
  }
  template <typename T>
  std::vector<T> Vec() {
    const uint32_t n = Get<uint32_t>();
    Need(sizeof(T) * n);
    std::vector<T> v(n);
    Raw(v.data(), sizeof(T) * n);
    return v;
  }
  std::string Str() {
    const uint64_t n = Get<uint64_t>();
    if (n > b_.size() - pos_) ThrowInput(path_, field_, "truncated string");
    std::string s = b_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  bool AtEnd() const { return pos_ == b_.size(); }

 private:
  void Need(size_t n) const {
    if (n > b_.size() - pos_) ThrowInput(path_, field_, "truncated file");
  }
  const std::string& b_;
  const std::string& path_;
  std::string field_;
  size_t pos_ = 0;
};

}  // namespace safevln
