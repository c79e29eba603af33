#include "safevln/nn/train_state.h"

#include <filesystem>
#include <system_error>
#include <vector>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/json_diff.h"

namespace safevln {
namespace fs = std::filesystem;

TrainStateStore::TrainStateStore(std::string dir, nlohmann::json config,
                                 std::set<std::string> config_ignored)
    : dir_(std::move(dir)), config_(std::move(config)), ignored_(std::move(config_ignored)) {}

std::string TrainStateStore::PathFor(int step, const std::string& name) const {
  MakeDirs(dir_ + "/resume");
  return dir_ + "/resume/" + std::to_string(step) + "_" + name;
}

void TrainStateStore::Commit(int steps_done, const nlohmann::json& data) const {
  WriteJsonFile(state_path(), {{"format", "safevln-train-state-2"},
                               {"steps_done", steps_done},
                               {"config", config_},
                               {"data", data}});
  // Files of other steps: earlier ones are superseded, later ones are leftovers of a run that
  // was killed before its commit.
  const std::string keep = std::to_string(steps_done) + "_";
  std::error_code ec;
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(dir_ + "/resume", ec)) {
    if (entry.path().filename().string().rfind(keep, 0) != 0) stale.push_back(entry.path());
  }
  for (const fs::path& p : stale) fs::remove(p, ec);
}

std::optional<CommittedTrainState> TrainStateStore::Load() const {
  if (!FileExists(state_path())) return std::nullopt;
  const nlohmann::json st = ReadJsonFile(state_path());
  if (st.value("format", "") != "safevln-train-state-2") {
    ThrowInput(state_path(), "format",
               "written by an older safevln (no consistent checkpoint set); train again without "
               "--resume into a new --out");
  }
  if (const auto d = FirstJsonDifference(st.at("config"), config_, ignored_)) {
    ThrowInput(state_path(), "config." + d->field,
               "the run being resumed recorded " + d->recorded + ", now " + d->now +
                   " (resume with the same settings, or train into a new --out)");
  }
  CommittedTrainState out;
  out.steps_done = st.at("steps_done").get<int>();
  out.data = st.at("data");
  return out;
}

}  // namespace safevln
