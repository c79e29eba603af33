#include "safevln/eval/run_journal.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/json_diff.h"

namespace safevln {
namespace {

constexpr const char* kConfigFile = "/run_config.json";
constexpr const char* kJournalFile = "/episodes.jsonl";
// metrics.json first: it is the completion marker.
constexpr const char* kFinalFiles[] = {"/metrics.json", "/results.json", "/metrics.csv",
                                       "/table.md", "/trajectories.jsonl"};

double NumberOrNan(const nlohmann::json& v) {
  return v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

void RemoveFinalFiles(const std::string& dir) {
  for (const char* f : kFinalFiles) std::remove((dir + f).c_str());
}

// episodes.rank<k>.jsonl of an MPI run's ranks k > 0, by name.
std::vector<std::string> RankJournals(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& f : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = f.path().filename().string();
    if (name.rfind("episodes.rank", 0) == 0 && name.size() > 19 &&
        name.compare(name.size() - 6, 6, ".jsonl") == 0) {
      out.push_back(f.path().string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

void AppendRecords(const std::string& path, const std::vector<EpisodeResult>& records) {
  std::string lines;
  for (const EpisodeResult& r : records) lines += EpisodeRecordJson(r).dump() + "\n";
  WriteFileAtomic(path, (FileExists(path) ? ReadFileBytes(path) : std::string()) + lines);
}

// The journal's complete records; a line that does not parse is acceptable only as the last
// one (torn by a kill) and is dropped. The file is rewritten with the kept lines so that new
// lines are not appended to a torn one.
std::map<int, EpisodeResult> RecoverJournal(const std::string& path) {
  std::map<int, EpisodeResult> done;
  if (!FileExists(path)) return done;
  std::istringstream in(ReadFileBytes(path));
  std::string line, kept;
  int line_no = 0;
  bool torn = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (torn) ThrowInput(path, "line " + std::to_string(line_no - 1), "corrupt record");
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object() || in.eof()) {  // no newline: torn as well
      torn = true;
      continue;
    }
    EpisodeResult r = EpisodeFromRecord(j);
    const int id = r.episode_id;
    done[id] = std::move(r);
    kept += line + "\n";
  }
  WriteFileAtomic(path, kept);
  return done;
}

}  // namespace

nlohmann::json EpisodeRecordJson(const EpisodeResult& r) {
  nlohmann::json metrics;
  for (const std::string& name : MetricNames()) metrics[name] = MetricValue(r.metrics, name);
  nlohmann::json obstacles = nlohmann::json::array();
  for (const NavObstacle& o : r.trace.obstacles) {
    if (o.shape != NavObstacle::Shape::kCylinder) continue;  // the results list cylinders
    const Vec3f& c = o.base_center;
    obstacles.push_back(
        {{"base_center", {c.x(), c.y(), c.z()}}, {"radius", o.radius}, {"height", o.height}});
  }
  return {{"episode_id", r.episode_id},
          {"scene_id", r.scene_id},
          {"instruction_text", r.instruction_text},
          {"metrics", metrics},
          {"agent_stats", r.agent_stats},
          {"obstacles", obstacles},
          {"initial_geodesic_m", r.trace.initial_geodesic_m},
          {"trajectory", TrajectoryJson(r)}};
}

EpisodeResult EpisodeFromRecord(const nlohmann::json& j) {
  EpisodeResult r;
  r.episode_id = j.at("episode_id").get<int>();
  r.scene_id = j.at("scene_id").get<std::string>();
  r.instruction_text = j.at("instruction_text").get<std::string>();
  for (const std::string& name : MetricNames()) {
    MetricRef(r.metrics, name) = NumberOrNan(j.at("metrics").at(name));
  }
  r.agent_stats = j.at("agent_stats");
  for (const auto& o : j.at("obstacles")) {
    const auto& c = o.at("base_center");
    r.trace.obstacles.push_back(NavObstacle::Cylinder(
        Vec3f(c.at(0).get<float>(), c.at(1).get<float>(), c.at(2).get<float>()),
        o.at("radius").get<float>(), o.at("height").get<float>()));
  }
  r.trace.initial_geodesic_m = NumberOrNan(j.at("initial_geodesic_m"));
  TrajectoryFromJson(j.at("trajectory"), &r);
  return r;
}

bool RunIsComplete(const std::string& dir) { return FileExists(dir + "/metrics.json"); }

bool HoldsRun(const std::string& dir) {
  return RunIsComplete(dir) || FileExists(dir + kConfigFile);
}

std::map<int, EpisodeResult> BeginRun(const std::string& dir, const nlohmann::json& config,
                                      bool resume, const std::set<std::string>& ignored) {
  MakeDirs(dir);
  const std::string config_path = dir + kConfigFile, journal = dir + kJournalFile;
  if (resume && FileExists(config_path)) {
    const nlohmann::json recorded = ReadJsonFile(config_path);
    if (const auto d = FirstJsonDifference(recorded, config, ignored)) {
      ThrowInput(config_path, d->field.empty() ? "config" : d->field,
                 "the run being resumed recorded " + d->recorded + ", now " + d->now +
                     " (resume with the same settings, or start a new run)");
    }
    RemoveFinalFiles(dir);
    MergeRankJournals(dir);
    return RecoverJournal(journal);
  }
  RemoveFinalFiles(dir);
  std::remove(journal.c_str());
  for (const std::string& other : RankJournals(dir)) std::remove(other.c_str());
  WriteJsonFile(config_path, config);
  return {};
}

void MergeRankJournals(const std::string& dir) {
  for (const std::string& other : RankJournals(dir)) {
    std::vector<EpisodeResult> records;
    for (auto& [id, r] : RecoverJournal(other)) records.push_back(std::move(r));
    AppendRecords(dir + kJournalFile, records);
    std::remove(other.c_str());
  }
}

std::string JournalPath(const std::string& dir, int rank) {
  return rank == 0 ? dir + kJournalFile : dir + "/episodes.rank" + std::to_string(rank) + ".jsonl";
}

EpisodeJournal::EpisodeJournal(const std::string& dir, int rank) : path_(JournalPath(dir, rank)) {
  file_ = std::fopen(path_.c_str(), "a");
  if (!file_) ThrowInput(path_, "", std::string("cannot append: ") + std::strerror(errno));
}

EpisodeJournal::~EpisodeJournal() {
  if (file_) std::fclose(file_);
}

void EpisodeJournal::Append(const EpisodeResult& r) {
  const std::string line = EpisodeRecordJson(r).dump() + "\n";
  std::lock_guard<std::mutex> lock(mu_);
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() || std::fflush(file_) != 0 ||
      ::fsync(::fileno(file_)) != 0) {
    ThrowInput(path_, "", std::string("write failed: ") + std::strerror(errno));
  }
}

}  // namespace safevln
