#include "safevln/sensors/carmen_log.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/math.h"
#include "safevln/core/printable.h"

namespace safevln {
namespace {

constexpr float kFlaserMaxRangeM = 80.0f;  // CARMEN's assumption for old-format lasers

std::vector<std::string_view> SplitWords(std::string_view line) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

// Cursor over the words of one laser line; every read names the field in its error.
class LineReader {
 public:
  LineReader(const std::vector<std::string_view>& words, const std::string& file, int line)
      : words_(words), file_(file), line_(line) {}

  double Double(const char* field) {
    const std::string word(Next(field));
    char* end = nullptr;
    const double v = std::strtod(word.c_str(), &end);
    if (end == word.c_str() || *end != '\0')
      Fail(field, "expected a number, got '" + PrintableExcerpt(word) + "'");
    return v;
  }
  int Count(const char* field) {
    const double v = Double(field);
    if (!(v >= 0.0 && v <= 1e6) || v != std::floor(v)) {
      Fail(field, "expected a non-negative integer count");
    }
    return static_cast<int>(v);
  }
  Pose2D Pose(const char* field) {
    Pose2D p;
    p.x = Double(field);
    p.y = Double(field);
    p.theta = Double(field);
    return p;
  }
  void Skip(int n, const char* field) {
    for (int i = 0; i < n; ++i) Next(field);
  }
  size_t remaining() const { return words_.size() - pos_; }
  [[noreturn]] void Fail(const std::string& field, const std::string& problem) const {
    ThrowInput(file_, "line " + std::to_string(line_) + ": " + std::string(words_[0]) + " " + field,
               problem);
  }

 private:
  std::string_view Next(const char* field) {
    if (pos_ >= words_.size()) Fail(field, "line ends early (truncated message)");
    return words_[pos_++];
  }

  const std::vector<std::string_view>& words_;
  const std::string& file_;
  int line_;
  size_t pos_ = 1;  // words_[0] is the message name
};

double GuessFlaserIncrement(int n) {
  if (n == 180 || n == 181) return kPi / 180.0;
  if (n == 360 || n == 361) return kPi / 360.0;
  if (n == 400 || n == 401) return kPi / 720.0;
  return n > 1 ? kPi / (n - 1) : kPi;
}

void ReadRanges(LineReader& r, int n, LaserScan* scan) {
  scan->ranges.resize(n);
  for (int i = 0; i < n; ++i) {
    const double v = r.Double("range reading");
    if (v < 0.0) r.Fail("range reading " + std::to_string(i), "negative range");
    scan->ranges[i] = static_cast<float>(v);
  }
}

// ipc_timestamp host logger_timestamp close every message; `optional_fields` may precede them
// (turn_axis of ROBOTLASER1, absent in older logs).
void ReadTrailer(LineReader& r, size_t optional_fields, CarmenLaser* out) {
  if (r.remaining() < 3) r.Fail("timestamps", "expected ipc_timestamp host logger_timestamp");
  if (r.remaining() > 3 + optional_fields) {
    r.Fail("timestamps", "unexpected extra fields (num_readings does not match the line?)");
  }
  r.Skip(static_cast<int>(r.remaining()) - 3, "trailer");
  out->scan.time = r.Double("ipc_timestamp");
  r.Skip(1, "host");
  out->logger_timestamp = r.Double("logger_timestamp");
}

CarmenLaser ParseFlaser(LineReader& r) {
  CarmenLaser out;
  const int n = r.Count("num_readings");
  out.scan.angle_min = static_cast<float>(-kPi / 2.0);
  out.scan.angle_increment = static_cast<float>(GuessFlaserIncrement(n));
  out.scan.range_min = 0.0f;
  out.scan.range_max = kFlaserMaxRangeM;
  ReadRanges(r, n, &out.scan);
  out.laser_pose = r.Pose("laser pose");
  out.robot_pose = r.Pose("odometry pose");
  ReadTrailer(r, 0, &out);
  return out;
}

CarmenLaser ParseRobotLaser(LineReader& r) {
  CarmenLaser out;
  out.robot_laser = true;
  r.Skip(1, "laser_type");
  out.scan.angle_min = static_cast<float>(r.Double("start_angle"));
  r.Skip(1, "field_of_view");
  out.scan.angle_increment = static_cast<float>(r.Double("angular_resolution"));
  out.scan.range_max = static_cast<float>(r.Double("maximum_range"));
  out.scan.range_min = 0.0f;
  r.Skip(2, "accuracy remission_mode");
  ReadRanges(r, r.Count("num_readings"), &out.scan);
  r.Skip(r.Count("num_remissions"), "remission");
  out.laser_pose = r.Pose("laser pose");
  out.robot_pose = r.Pose("robot pose");
  r.Skip(4, "tv rv forward_safety_dist side_safety_dist");
  ReadTrailer(r, 1, &out);
  if (!(out.scan.range_max > 0.0f)) r.Fail("maximum_range", "expected > 0");
  return out;
}

}  // namespace

std::vector<CarmenLaser> ParseCarmenLog(const std::string& text, const std::string& name) {
  std::vector<CarmenLaser> scans;
  size_t begin = 0;
  int line_no = 0;
  while (begin < text.size()) {
    size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    ++line_no;
    const std::string_view line(text.data() + begin, end - begin);
    begin = end + 1;
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string_view> words = SplitWords(line);
    if (words.empty()) continue;
    const bool flaser = words[0] == "FLASER";
    if (!flaser && words[0] != "ROBOTLASER1") continue;
    LineReader reader(words, name, line_no);
    CarmenLaser laser = flaser ? ParseFlaser(reader) : ParseRobotLaser(reader);
    laser.line = line_no;
    scans.push_back(std::move(laser));
  }
  return scans;
}

std::vector<CarmenLaser> ReadCarmenLog(const std::string& path) {
  return ParseCarmenLog(ReadFileBytes(path), path);
}

}  // namespace safevln
