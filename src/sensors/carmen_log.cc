#include "safevln/sensors/carmen_log.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string_view>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/math.h"
#include "safevln/core/printable.h"

namespace safevln {
namespace {

constexpr double kDefaultFlaserMaxRangeM = 80.0;  // CARMEN's assumption for old-format lasers
constexpr double kDefaultFlaserFovDeg = 180.0;

struct FlaserParams {
  double max_range_m = kDefaultFlaserMaxRangeM;
  double resolution_deg = 0.0;  // 0 = carmen_laser_guess_angle_increment's guess from n
  double fov_deg = kDefaultFlaserFovDeg;
  bool from_log = false;
};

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

// CARMEN reports "nothing within range" as the maximum range itself or a reading beyond it, so
// readings >= max_range_m become +inf (LaserScan's no return), never a hit at the maximum.
void ReadRanges(LineReader& r, int n, double max_range_m, LaserScan* scan) {
  scan->ranges.resize(n);
  for (int i = 0; i < n; ++i) {
    const double v = r.Double("range reading");
    if (v < 0.0) r.Fail("range reading " + std::to_string(i), "negative range");
    scan->ranges[i] =
        v >= max_range_m ? std::numeric_limits<float>::infinity() : static_cast<float>(v);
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

CarmenLaser ParseFlaser(LineReader& r, const FlaserParams& params) {
  CarmenLaser out;
  const int n = r.Count("num_readings");
  out.scan.angle_min = static_cast<float>(-DegToRad(params.fov_deg) / 2.0);
  out.scan.angle_increment = static_cast<float>(
      params.resolution_deg > 0.0 ? DegToRad(params.resolution_deg) : GuessFlaserIncrement(n));
  out.scan.range_min = 0.0f;
  out.scan.range_max = static_cast<float>(params.max_range_m);
  out.params_from_log = params.from_log;
  ReadRanges(r, n, params.max_range_m, &out.scan);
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
  out.params_from_log = true;
  if (!(out.scan.range_max > 0.0f && std::isfinite(out.scan.range_max))) {
    r.Fail("maximum_range", "expected a finite range > 0");
  }
  r.Skip(2, "accuracy remission_mode");
  ReadRanges(r, r.Count("num_readings"), out.scan.range_max, &out.scan);
  r.Skip(r.Count("num_remissions"), "remission");
  out.laser_pose = r.Pose("laser pose");
  out.robot_pose = r.Pose("robot pose");
  r.Skip(4, "tv rv forward_safety_dist side_safety_dist");
  ReadTrailer(r, 1, &out);
  return out;
}

// PARAM name value [host timestamp]: the front laser's parameters apply to the FLASER lines that
// follow (RLASER lines are not read, so the rear laser's are not needed).
void ApplyParam(LineReader& r, const std::string& name, FlaserParams* params) {
  double* target = nullptr;
  double lo = 0.0, hi = 0.0;
  if (name == "robot_front_laser_max") {
    target = &params->max_range_m;
    hi = 1e4;
  } else if (name == "laser_front_laser_resolution") {
    target = &params->resolution_deg;
    hi = 10.0;
  } else if (name == "laser_front_laser_fov") {
    target = &params->fov_deg;
    hi = 360.0;
  } else {
    return;
  }
  r.Skip(1, "name");
  const double v = r.Double("value");
  if (!(v > lo && v <= hi)) {
    r.Fail(name, "expected a value in (" + std::to_string(static_cast<int>(lo)) + ", " +
                     std::to_string(static_cast<int>(hi)) + "]");
  }
  *target = v;
  params->from_log = true;
}

}  // namespace

std::vector<CarmenLaser> ParseCarmenLog(const std::string& text, const std::string& name) {
  std::vector<CarmenLaser> scans;
  FlaserParams params;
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
    LineReader reader(words, name, line_no);
    if (words[0] == "PARAM" && words.size() >= 2) {
      ApplyParam(reader, std::string(words[1]), &params);  // words[1] is the name
      continue;
    }
    const bool flaser = words[0] == "FLASER";
    if (!flaser && words[0] != "ROBOTLASER1") continue;
    CarmenLaser laser = flaser ? ParseFlaser(reader, params) : ParseRobotLaser(reader);
    laser.line = line_no;
    scans.push_back(std::move(laser));
  }
  return scans;
}

std::vector<CarmenLaser> ReadCarmenLog(const std::string& path) {
  return ParseCarmenLog(ReadFileBytes(path), path);
}

}  // namespace safevln
