// A progress bar on stderr (redrawn in place on a terminal, sparse lines otherwise).
#pragma once

#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace safevln {

class ProgressBar {
 public:
  ProgressBar(std::string label, size_t total, bool enabled = true);
  ~ProgressBar();
  // Thread-safe; `note` is shown after the counters (e.g. "loss 0.12").
  void Advance(size_t n = 1, const std::string& note = "");
  void Finish();

 private:
  void Draw(bool final_line);
  std::string label_;
  size_t total_;
  size_t done_ = 0;
  bool enabled_;
  bool tty_;
  bool finished_ = false;
  std::string note_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  std::mutex mu_;
};

// Wall-clock stopwatch.
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  void Reset() { start_ = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace safevln
