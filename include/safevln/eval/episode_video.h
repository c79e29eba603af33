// The episode video: the agent's first-person RGB view beside the top-down map with the
// trajectory growing, collisions and re-selections marked as they happen, written as an
// animated PNG.
#pragma once

#include <string>
#include <vector>

#include "safevln/eval/episode_runner.h"

namespace safevln {

struct EpisodeVideoOptions {
  int view_px = 400;         // first-person view: view_px x (3/4 view_px)
  int frame_delay_ms = 150;  // per frame
  int max_frames = 400;      // every k-th action when the episode is longer
  std::string run_label;     // shown in the status line
  float success_radius_m = 3.0f;
  // Throws InputError naming --view-width, --frame-ms or --max-frames.
  void Validate() const;
};

// Runs one episode (the agent's actions and results are those of an ordinary run), rendering the
// agent's view before every action, and writes the video to `path`: one frame per action (or
// per k-th, see max_frames), then the final state held for about a second. Returns the result;
// `frames_written` (optional) gets the frame count.
EpisodeResult WriteEpisodeVideo(const EpisodeFile& file, int episode_id, const GroundTruth* gt,
                                const SceneResolver& scenes, const AgentFactory& make_agent,
                                const RunConfig& config, const EpisodeVideoOptions& options,
                                const std::string& path, int* frames_written = nullptr);

// The `n` episode ids of `run` with the most colliding steps (ties: lower id), e.g. the episodes
// `eval --video N` films.
std::vector<int> MostCollidingEpisodes(const RunResult& run, int n);

}  // namespace safevln
