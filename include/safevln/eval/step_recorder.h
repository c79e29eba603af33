// An agent wrapper for pictures and videos: it passes every call to the wrapped agent unchanged
// (same actions, same results) and records, per action, the pose the action was chosen at, the
// wrapped agent's re-selection count after choosing it and, when asked, the first-person RGB
// view at that pose (rendered from the simulator's ray scene, so the simulator is untouched).
#pragma once

#include <memory>
#include <vector>

#include "safevln/core/image.h"
#include "safevln/eval/episode_runner.h"

namespace safevln {

struct RecordedStep {
  AgentState state;      // before the action
  int reselections = 0;  // agent stat "reselections" after choosing the action (0 if absent)
  ImageU8 rgb;           // first-person view at `state`; empty unless frames were asked for
};

struct StepRecording {
  std::vector<RecordedStep> steps;
  // Action indices at which the re-selection count grew.
  std::vector<int> ReselectionSteps() const;
};

struct FirstPersonCamera {
  int width = 0;  // 0 = no frames
  int height = 0;
  double hfov_deg = 90.0;
  float height_m = 1.25f;  // above the agent's feet
};

// A factory whose agents wrap those of `inner` and append to `*recording` (one episode at a
// time: use it with a single-threaded run).
AgentFactory RecordingFactory(const AgentFactory& inner, std::shared_ptr<StepRecording> recording,
                              const FirstPersonCamera& camera = {});

}  // namespace safevln
