// safevln lidar waypoints LOG: safe waypoints from every scan of a real CARMEN log (the
// collision-avoidance half of Safe-VLN on a robot: scans in, waypoints out), with CSVs, a JSON
// summary and pictures.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "command_registry.h"
#include "flag_checks.h"
#include "run_manifest.h"
#include "safevln/agent/scan_waypoints.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/json_number.h"
#include "safevln/core/number_text.h"
#include "safevln/core/output_path.h"
#include "safevln/core/peak_memory.h"
#include "safevln/core/point_index.h"
#include "safevln/core/progress.h"
#include "safevln/core/sha256.h"
#include "safevln/eval/compare.h"
#include "safevln/eval/scan_figures.h"
#include "safevln/eval/waypoint_eval.h"
#include "safevln/sensors/carmen_log.h"

namespace safevln::cli {
namespace {

struct LidarWaypointOptions {
  std::string log;
  std::string out;  // default: a free out/lidar_waypoints[-N]
  float delta = 1e-4f;
  float min_score = ScanWaypointConfig().min_score;
  std::string mask = "2d";  // MaskSpec grammar; only a 2-D mask applies to a real scan
  float margin_m = 0.5f;
  float robot_radius_m = 0.1f;
  int64_t max_scans = 0;
  std::vector<size_t> pictures;
  bool json = false;
  bool progress = true;
  std::string command_line;
  nlohmann::json flags;  // FlagValues of the command
};

void RequireNonNegative(float v, const char* flag) {
  if (!(v >= 0.0f) || !std::isfinite(v)) throw ConfigError(flag, "must be a finite number >= 0");
}

// `--mask`: a real scan is one 2-D LiDAR at the robot's own height, so only "2d" with an
// optional ",c=<m>" clearance applies.
MaskSpec ParseScanMask(const std::string& text) {
  MaskSpec m;
  try {
    m = ParseMaskSpec(text);
  } catch (const ConfigError& e) {
    throw ConfigError("--mask", e.problem());
  }
  if (!m.use_2d || m.use_3d) {
    throw ConfigError("--mask", "'" + text +
                                    "': a real scan gives only the 2-D mask (expected 2d or "
                                    "2d,c=<clearance m>)");
  }
  if (text.find('@') != std::string::npos) {
    throw ConfigError("--mask", "'" + text +
                                    "': the scan was taken at the robot's LiDAR height, which "
                                    "is not chosen here (write 2d, optionally 2d,c=<m>)");
  }
  return m;
}

ScanWaypointConfig MakeConfig(const LidarWaypointOptions& o) {
  RequireNonNegative(o.delta, "--delta");
  const MaskSpec mask = ParseScanMask(o.mask);
  RequireNonNegative(o.margin_m, "--margin");
  RequireNonNegative(o.robot_radius_m, "--robot-radius");
  if (!(o.min_score >= 0.0f && o.min_score < 1.0f)) {
    throw ConfigError("--min-score", "must be in [0, 1) (0 keeps every NMS pick)");
  }
  ScanWaypointConfig c;
  c.delta = o.delta;
  c.min_score = o.min_score;
  mask.ApplyTo(&c.mask);
  c.geometric.margin_m = o.margin_m;
  c.Validate();
  return c;
}

struct ScanRecord {
  const CarmenLaser* laser = nullptr;
  ScanWaypoints proposal;
  double propose_us = 0.0;
  std::vector<Pose2D> world;  // per waypoint: its pose in the log's world frame
  // Per waypoint: distance to the nearest hit of ANY scan of the log (the map the other scans
  // saw), +inf beyond LogClearanceCellM().
  std::vector<float> log_clearance_m;
};

// Log clearances are exact up to this distance (at least the reported robot radius).
float LogClearanceCellM(float robot_radius_m) { return std::max(0.5f, robot_radius_m); }

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Num(double v) { return FormatCell("%.6g", v); }

// Epoch timestamps need all their digits: 6 significant ones merge hundreds of scans.
std::string TimeOf(const CarmenLaser& l) {
  return l.scan.time ? ExactNumber(*l.scan.time) : kUndefinedCell;
}

std::string WaypointsCsv(const std::vector<ScanRecord>& records) {
  std::ostringstream s;
  s << "scan,line,time_s,k,heading_bin,range_bin,rel_heading_rad,distance_m,forward_m,left_m,"
       "world_x_m,world_y_m,world_theta_rad,score,clearance_m,log_clearance_m,in_mask\n";
  for (size_t i = 0; i < records.size(); ++i) {
    const CarmenLaser& l = *records[i].laser;
    const auto& ws = records[i].proposal.waypoints;
    for (size_t k = 0; k < ws.size(); ++k) {
      const ScanWaypoint& w = ws[k];
      const Pose2D& p = records[i].world[k];
      s << i << ',' << l.line << ',' << TimeOf(l) << ',' << k << ',' << w.heading_bin << ','
        << w.range_bin << ',' << Num(w.rel_heading_rad) << ',' << Num(w.distance_m) << ','
        << Num(w.forward_m) << ',' << Num(w.left_m) << ',' << Num(p.x) << ',' << Num(p.y) << ','
        << Num(p.theta) << ',' << Num(w.score) << ',' << Num(w.clearance_m) << ','
        << Num(records[i].log_clearance_m[k]) << ',' << (w.in_mask ? 1 : 0) << '\n';
    }
  }
  return s.str();
}

float MinClearance(const ScanWaypoints& p) {
  float m = kInf;
  for (const ScanWaypoint& w : p.waypoints) m = std::min(m, w.clearance_m);
  return m;
}

std::string ScansCsv(const std::vector<ScanRecord>& records) {
  std::ostringstream s;
  s << "scan,line,time_s,pose_x_m,pose_y_m,pose_theta_rad,covered_rows,p_o,waypoints,"
       "min_clearance_m,propose_us\n";
  for (size_t i = 0; i < records.size(); ++i) {
    const CarmenLaser& l = *records[i].laser;
    const ScanWaypoints& p = records[i].proposal;
    s << i << ',' << l.line << ',' << TimeOf(l) << ',' << Num(l.laser_pose.x) << ','
      << Num(l.laser_pose.y) << ',' << Num(l.laser_pose.theta) << ',' << p.covered_rows << ','
      << Num(p.occupied_proportion) << ',' << p.waypoints.size() << ',' << Num(MinClearance(p))
      << ',' << Num(records[i].propose_us) << '\n';
  }
  return s.str();
}

nlohmann::json Summary(const LidarWaypointOptions& o, const std::vector<ScanRecord>& records,
                       const nlohmann::json& laser_params, double seconds) {
  const float mask_clearance_m = ParseScanMask(o.mask).clearance_m;
  size_t with = 0, total = 0, in_mask = 0, close = 0, close_log = 0, dropped = 0;
  size_t inside_clearance = 0;  // outside the mask, yet closer than --mask-clearance to a hit
  double p_o = 0.0;
  float min_clearance = kInf;
  std::vector<double> us;
  for (const ScanRecord& r : records) {
    const auto& ws = r.proposal.waypoints;
    with += ws.empty() ? 0 : 1;
    total += ws.size();
    p_o += r.proposal.occupied_proportion;
    us.push_back(r.propose_us);
    dropped += r.proposal.dropped_below_min_score;
    for (const float c : r.log_clearance_m) close_log += c < o.robot_radius_m ? 1 : 0;
    for (const ScanWaypoint& w : ws) {
      in_mask += w.in_mask ? 1 : 0;
      close += w.clearance_m < o.robot_radius_m ? 1 : 0;
      inside_clearance += !w.in_mask && w.clearance_m < mask_clearance_m ? 1 : 0;
      min_clearance = std::min(min_clearance, w.clearance_m);
    }
  }
  const double n = static_cast<double>(records.size());  // >= 1: an empty log is refused
  return {{"command", o.command_line},
          {"flags", o.flags},
          {"git_commit", GitCommit()},
          {"log", RecordedPath(o.log)},
          {"log_sha256", FileSha256(o.log)},
          {"config",
           {{"delta", o.delta},
            {"mask", o.mask},
            {"mask_clearance_m", mask_clearance_m},
            {"margin_m", o.margin_m},
            {"robot_radius_m", o.robot_radius_m},
            {"max_scans", o.max_scans},
            {"min_score", o.min_score},
            {"laser", laser_params},
            {"heatmap", "geometric (free range per heading from the scan)"}}},
          {"scans", records.size()},
          {"scans_with_waypoints", with},
          {"waypoints", total},
          {"waypoints_per_scan", total / n},
          {"mean_p_o", p_o / n},
          {"waypoints_in_mask", in_mask},
          {"picks_dropped_below_min_score", dropped},
          {"waypoints_outside_mask_within_clearance", inside_clearance},
          {"waypoints_closer_than_robot_radius", close},
          {"waypoints_closer_than_robot_radius_to_any_scan", close_log},
          {"min_clearance_m", FiniteOrNull(min_clearance)},
          {"propose_us_median", FiniteOrNull(Percentile(us, 0.5))},
          {"propose_us_p95", FiniteOrNull(Percentile(us, 0.95))},
          {"seconds", seconds},
          {"scans_per_second", FiniteOrNull(records.size() / seconds)},
          {"peak_memory_mib", PeakMemoryMiB()}};
}

// The sensor configuration the scans were read with, and where it came from.
nlohmann::json LaserParams(const std::vector<CarmenLaser>& lasers) {
  const LaserScan& first = lasers.front().scan;
  bool uniform = true;
  for (const CarmenLaser& l : lasers) {
    uniform = uniform && l.scan.range_max == first.range_max &&
              l.scan.angle_min == first.angle_min &&
              l.scan.angle_increment == first.angle_increment &&
              l.params_from_log == lasers.front().params_from_log;
  }
  return {{"range_max_m", first.range_max},
          {"angle_min_rad", first.angle_min},
          {"angle_increment_rad", first.angle_increment},
          {"source", lasers.front().params_from_log ? "log" : "CARMEN defaults (SICK LMS)"},
          {"same_for_every_scan", uniform}};
}

std::vector<ScanRecord> ProposeAll(const std::vector<CarmenLaser>& lasers,
                                   const ScanWaypointConfig& config, bool progress) {
  std::vector<ScanRecord> records(lasers.size());
  ProgressBar bar("scans", lasers.size(), progress);
  for (size_t i = 0; i < lasers.size(); ++i) {
    const Stopwatch watch;
    records[i].proposal = ProposeScanWaypoints(lasers[i].scan, config);
    records[i].propose_us = watch.Seconds() * 1e6;
    records[i].laser = &lasers[i];
    bar.Advance();
  }
  bar.Finish();
  return records;
}

// Places every hit and waypoint in the log's world frame once; the CSV, the map and the log
// clearances all read these.
std::vector<LoggedWaypoints> PlaceInWorld(std::vector<ScanRecord>* records) {
  std::vector<LoggedWaypoints> out;
  for (ScanRecord& r : *records) {
    LoggedWaypoints l;
    l.pose = r.laser->laser_pose;
    for (const Vec2f& h : r.proposal.hits) {
      const Pose2D p = ToWorld(l.pose, h.x(), h.y());
      l.hits_world.emplace_back(p.x, p.y);
    }
    for (const ScanWaypoint& w : r.proposal.waypoints) {
      r.world.push_back(ToWorld(l.pose, w.forward_m, w.left_m));
      l.waypoints_world.emplace_back(r.world.back().x, r.world.back().y);
    }
    out.push_back(std::move(l));
  }
  return out;
}

void AddLogClearance(const std::vector<LoggedWaypoints>& world, float cell_m,
                     std::vector<ScanRecord>* records) {
  std::vector<Vec2f> all_hits;
  for (const LoggedWaypoints& l : world) {
    all_hits.insert(all_hits.end(), l.hits_world.begin(), l.hits_world.end());
  }
  const PointIndex2D index(all_hits, cell_m);
  for (size_t i = 0; i < records->size(); ++i) {
    for (const Vec2f& w : world[i].waypoints_world) {
      (*records)[i].log_clearance_m.push_back(index.NearestWithinCell(w));
    }
  }
}

double NumberOf(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : kNaN; }

void PrintTable(const nlohmann::json& s, const std::string& out) {
  std::printf(
      "| scans | with waypoints | waypoints / scan | mean p_o (%%) | in mask | "
      "clearance < robot radius (this scan / any scan) | min clearance m | median us / scan |\n"
      "|---|---|---|---|---|---|---|---|\n");
  std::printf("| %zu | %zu | %s | %s | %zu | %zu / %zu | %s | %s |\n", s["scans"].get<size_t>(),
              s["scans_with_waypoints"].get<size_t>(),
              TableCell(NumberOf(s["waypoints_per_scan"]), 2).c_str(),
              PercentTableCell(NumberOf(s["mean_p_o"]), 1).c_str(),
              s["waypoints_in_mask"].get<size_t>(),
              s["waypoints_closer_than_robot_radius"].get<size_t>(),
              s["waypoints_closer_than_robot_radius_to_any_scan"].get<size_t>(),
              TableCell(NumberOf(s["min_clearance_m"]), 3).c_str(),
              TableCell(NumberOf(s["propose_us_median"]), 1).c_str());
  std::printf("%zu scans in %.1f s (%s scans/s), peak memory %.0f MiB\n", s["scans"].get<size_t>(),
              NumberOf(s["seconds"]), TableCell(NumberOf(s["scans_per_second"]), 0).c_str(),
              NumberOf(s["peak_memory_mib"]));
  std::printf("wrote %s/{waypoints.csv, scans.csv, summary.json, map.png, scan_<i>.png}\n",
              out.c_str());
}

// World positions are drawn and indexed, so a NaN or absurd pose must stop the run here.
void RequireFinitePoses(const std::string& path, const std::vector<CarmenLaser>& lasers) {
  constexpr double kMaxAbsM = 1e6;
  for (const CarmenLaser& l : lasers) {
    const Pose2D& p = l.laser_pose;
    if (std::isfinite(p.theta) && std::abs(p.x) < kMaxAbsM && std::abs(p.y) < kMaxAbsM) continue;
    throw InputError(path, "line " + std::to_string(l.line) + ": laser pose",
                     "x, y must be finite and within 1e6 m, theta finite");
  }
}

void RunLidarWaypoints(LidarWaypointOptions o) {
  const ScanWaypointConfig config = MakeConfig(o);
  const Stopwatch watch;
  o.out = o.out.empty() ? FreeOutputPath("out/lidar_waypoints", OutputKind::kDirectory) : o.out;
  CheckOutputWritable(o.out, OutputKind::kDirectory, "--out");
  std::vector<CarmenLaser> lasers = ReadCarmenLog(o.log);
  if (lasers.empty())
    throw InputError(o.log, "laser messages", "none found (expected FLASER or ROBOTLASER1 lines)");
  const auto max_scans = static_cast<size_t>(o.max_scans);
  if (max_scans > 0 && lasers.size() > max_scans) lasers.resize(max_scans);
  RequireFinitePoses(o.log, lasers);
  if (o.pictures.empty()) o.pictures = {0, lasers.size() / 2};
  for (const size_t i : o.pictures) {
    if (i >= lasers.size()) {
      throw ConfigError("--pictures", "scan " + std::to_string(i) + " is beyond the last scan (" +
                                          std::to_string(lasers.size() - 1) + ")");
    }
  }
  std::vector<ScanRecord> records = ProposeAll(lasers, config, o.progress && !o.json);
  const std::vector<LoggedWaypoints> world = PlaceInWorld(&records);
  AddLogClearance(world, LogClearanceCellM(o.robot_radius_m), &records);
  MakeDirs(o.out);
  // A rerun into the same directory must not leave the old summary beside new files.
  std::remove((o.out + "/summary.json").c_str());
  for (const size_t i : o.pictures) {
    WriteFigure(o.out + "/scan_" + std::to_string(i) + ".png",
                ScanWaypointsFigure(records[i].proposal, "Scan " + std::to_string(i)),
                FigureFormat::kPng);
  }
  const std::string log_name = std::filesystem::path(o.log).filename().string();
  WriteFigure(o.out + "/map.png", LogMapFigure(world, "Safe waypoints of " + log_name),
              FigureFormat::kPng);
  WriteFileAtomic(o.out + "/waypoints.csv", WaypointsCsv(records));
  WriteFileAtomic(o.out + "/scans.csv", ScansCsv(records));
  const nlohmann::json summary = Summary(o, records, LaserParams(lasers), watch.Seconds());
  WriteJsonFile(o.out + "/summary.json", summary);  // last: its presence marks a complete run
  if (o.json) {
    std::printf("%s\n", summary.dump().c_str());
  } else {
    PrintTable(summary, o.out);
  }
}

void AddLidarCommands(CLI::App& app) {
  auto* lidar =
      app.add_subcommand("lidar", "Real LiDAR scans: Safe-VLN's occupancy mask and safe waypoints");
  lidar->require_subcommand(1);
  auto o = std::make_shared<LidarWaypointOptions>();
  auto* w = lidar->add_subcommand(
      "waypoints",
      "Safe waypoints for every scan of a CARMEN log (FLASER / ROBOTLASER1, .log or .log.gz): "
      "a heatmap from the scan's free ranges, the occupancy mask, H* = norm(H + delta M), NMS; "
      "writes waypoints.csv (sensor and world frame), scans.csv, summary.json and PNGs");
  w->add_option("LOG", o->log, "CARMEN log file")->required()->check(CLI::ExistingFile);
  w->add_option("--out", o->out,
                "Output directory (default: out/lidar_waypoints, or the first free "
                "out/lidar_waypoints-N beside it)");
  w->add_option("--min-score", o->min_score,
                "Drop NMS picks whose fused score H* is below this (the heatmap sums to 1; the "
                "NMS always makes 5 picks, the extra ones come from the heatmap's tail next to "
                "walls; 0 keeps them all)")
      ->capture_default_str();
  w->add_option("--delta", o->delta,
                "Mask weight delta in H* = norm(H + delta M); 1 = a hard mask (no waypoint in an "
                "occupied cell)")
      ->capture_default_str();
  w->add_option("--mask", o->mask,
                "Occupancy mask SPEC (as eval --mask): 2d, optionally 2d,c=<m> (cells within "
                "this many metres of a hit are occupied too: a configuration-space mask). Only "
                "the 2-D mask applies to a real scan, at the height it was taken");
  w->add_option("--margin", o->margin_m,
                "Waypoints lie this far short of the free range of the most open directions (m)")
      ->capture_default_str();
  w->add_option("--robot-radius", o->robot_radius_m,
                "Report waypoints closer than this to a scan hit (m)")
      ->capture_default_str();
  w->add_option("--max-scans", o->max_scans, "Only the first N scans (0 = all)")
      ->capture_default_str()
      ->check(IntRange(0));
  w->add_option("--pictures", o->pictures, "Scan indices to draw (default: first and middle)")
      ->delimiter(',')
      ->check(IntRange(0));
  w->add_flag("--json", o->json, "Print the summary as one JSON object");
  w->add_flag("!--no-progress", o->progress, "No progress bar");
  w->callback([o, w] {
    o->command_line = CommandLine(w, "safevln lidar waypoints");
    o->flags = FlagValues(w);
    RunLidarWaypoints(*o);
  });
}

CommandRegistrar reg(62, AddLidarCommands);

}  // namespace
}  // namespace safevln::cli
