// Resumable training state that survives a kill (SIGKILL, power cut) at any moment. The files
// of a finished step (epoch, round) are written under step-tagged names
// (<dir>/resume/<step>_<name>), then <dir>/state.json is replaced atomically to name that step,
// and only then are the previous step's files removed. state.json therefore always names a
// complete, consistent set, and a resumed run starts from exactly that step.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>

namespace safevln {

struct CommittedTrainState {
  int steps_done = 0;
  nlohmann::json data;  // the trainer's own fields (best score, log, ...)
};

class TrainStateStore {
 public:
  // `config` is recorded with every commit and compared on Load; keys in `config_ignored`
  // may differ between the runs. Touches nothing until PathFor or Commit.
  TrainStateStore(std::string dir, nlohmann::json config, std::set<std::string> config_ignored);

  // Where a step's file `name` goes before Commit(steps_done = step); creates <dir>/resume.
  std::string PathFor(int step, const std::string& name) const;
  // Records `steps_done` (its files written at PathFor(steps_done, ...)) and `data`; then
  // removes the files of earlier steps.
  void Commit(int steps_done, const nlohmann::json& data) const;
  // The last committed state, nullopt when there is none. Throws InputError(state.json,
  // "config.<field>", ...) naming the first configuration field that differs from the recorded
  // one, and InputError when state.json is unreadable or of an older format.
  std::optional<CommittedTrainState> Load() const;

  std::string state_path() const { return dir_ + "/state.json"; }

 private:
  std::string dir_;
  nlohmann::json config_;
  std::set<std::string> ignored_;
};

}  // namespace safevln
