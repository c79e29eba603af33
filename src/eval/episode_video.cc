#include "safevln/eval/episode_video.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>

#include "safevln/core/apng.h"
#include "safevln/core/error.h"
#include "safevln/eval/episode_viz.h"
#include "safevln/eval/step_recorder.h"

namespace safevln {
namespace {

const Rgb kText{0, 0, 0}, kCollisionFrame{220, 0, 0}, kHeading{0, 0, 0};

struct VideoLayout {
  int header_h = 0, view_w = 0, view_h = 0, gap = 0, width = 0, height = 0;
};

// The key, under the view (the map's marks are those of the episode figure).
const char* const kKey[] = {
    "orange: trajectory; blue dashed: reference path",
    "red dots: collisions (red frame: this step collided)",
    "purple: re-selections; star: goal, dashed: success radius",
};
constexpr int kKeyLineH = 12;

std::string StatusLine(const Episode& e, const EpisodeVideoOptions& o, int step, int num_actions,
                       int collisions, int reselections) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), "episode %d | %s | step %d/%d | %d collisions | %d re-selections",
                e.episode_id, o.run_label.c_str(), step, num_actions, collisions, reselections);
  return buf;
}

std::string FinalLine(const EpisodeResult& r) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), "episode over: %s, NE %.2f m, N-C %.1f%%",
                r.metrics.success > 0 ? "success" : "no success", r.metrics.distance_to_goal,
                100.0 * r.metrics.collision_rate);
  return buf;
}

ImageU8 DrawFrame(const VideoLayout& l, const TopDownMap& map, const NavGraph& graph,
                  const EpisodeDrawing& drawing, const StepRecording& rec, int step,
                  const EpisodeVideoOptions& o) {
  const EpisodeTrace& t = drawing.result->trace;
  const int num_actions = static_cast<int>(t.collided.size());
  Canvas c(l.width, l.height, {255, 255, 255}, false);
  const int collisions =
      static_cast<int>(std::count(t.collided.begin(), t.collided.begin() + step, true));
  int reselections = 0;
  for (int i : drawing.reselection_steps) reselections += i < step;
  c.Text(4, 4, StatusLine(*drawing.episode, o, step, num_actions, collisions, reselections), kText);
  if (step == num_actions) c.Text(4, 16, FinalLine(*drawing.result), kText);
  // The view before action `step`; after the last action the last view stays.
  const int view = std::min(step, static_cast<int>(rec.steps.size()) - 1);
  if (view >= 0 && !rec.steps[view].rgb.empty()) c.Image(0, l.header_h, rec.steps[view].rgb);
  if (step > 0 && t.collided[step - 1]) {
    c.Rect(1, l.header_h + 1, l.view_w - 2, l.view_h - 2, {{}, kCollisionFrame, 4});
  }
  for (size_t i = 0; i < std::size(kKey); ++i) {
    c.Text(4, l.header_h + l.view_h + 6 + kKeyLineH * static_cast<int>(i), kKey[i], kText);
  }
  const MapPlacement at{&map, l.view_w + l.gap, l.header_h};
  c.Image(at.map_x, at.map_y, map.image);
  c.SetClip(at.map_x, at.map_y, map.image.width, map.image.height);
  DrawEpisodeMarks(c, at, graph, drawing, o.success_radius_m, step, 1);
  if (step < static_cast<int>(rec.steps.size())) {  // heading of the current pose
    const AgentState& s = rec.steps[step].state;
    const float yaw = s.Yaw();
    const Vec3f ahead = s.position + 0.6f * Vec3f(-std::sin(yaw), 0, -std::cos(yaw));
    c.Line(at.ToCanvas(s.position), at.ToCanvas(ahead), kHeading, 2);
  }
  c.ClearClip();
  return c.raster();
}

}  // namespace

void EpisodeVideoOptions::Validate() const {
  if (view_px < 64 || view_px > 1920) ThrowInput("", "--view-width", "must be in [64, 1920] px");
  if (frame_delay_ms < 10 || frame_delay_ms > 10000) {
    ThrowInput("", "--frame-ms", "must be in [10, 10000] ms");
  }
  if (max_frames < 2) ThrowInput("", "--max-frames", "must be >= 2");
}

EpisodeResult WriteEpisodeVideo(const EpisodeFile& file, int episode_id, const GroundTruth* gt,
                                const SceneResolver& scenes, const AgentFactory& make_agent,
                                const RunConfig& config, const EpisodeVideoOptions& o,
                                const std::string& path, int* frames_written) {
  o.Validate();
  const Episode& episode = FindEpisode(file, episode_id);
  auto recording = std::make_shared<StepRecording>();
  FirstPersonCamera camera;
  camera.width = o.view_px;
  camera.height = o.view_px * 3 / 4;
  camera.height_m = config.sim.panorama.camera_height_m;
  camera.hfov_deg = config.sim.panorama.hfov_deg;
  const EpisodeResult result = RunSingleEpisode(
      file, episode, gt, scenes, RecordingFactory(make_agent, recording, camera), config);
  const EpisodeSceneFiles files = LoadEpisodeScene(scenes, episode.scene_id);
  const RayScene scene(files.mesh);
  VideoLayout l;
  l.header_h = 30;
  l.view_w = camera.width;
  l.view_h = camera.height;
  l.gap = 8;
  const Vec3f size = files.mesh.Bounds().Size();
  // The map fits a box as high as the view is wide (a hair coarser, so that rounding up never
  // makes it larger).
  const float mpp = 1.001f * std::max(size.z() / l.view_w, size.x() / (1.5f * l.view_w));
  const TopDownMap map = EpisodeBaseMap(scene, files.navmesh, files.mesh, episode, mpp);
  l.width = l.view_w + l.gap + map.image.width;
  const int key_h = 6 + kKeyLineH * static_cast<int>(std::size(kKey));
  l.height = l.header_h + std::max(l.view_h + key_h, map.image.height);
  const EpisodeDrawing drawing{&episode, &result, recording->ReselectionSteps()};
  const int num_actions = static_cast<int>(result.trace.collided.size());
  const int stride = std::max(1, (num_actions + o.max_frames - 2) / (o.max_frames - 1));
  std::vector<ImageU8> frames;
  for (int step = 0; step < num_actions; step += stride) {
    frames.push_back(DrawFrame(l, map, files.graph, drawing, *recording, step, o));
  }
  const ImageU8 last = DrawFrame(l, map, files.graph, drawing, *recording, num_actions, o);
  const int hold = std::max(1, 1000 / o.frame_delay_ms);  // the end stays about a second
  for (int k = 0; k < hold; ++k) frames.push_back(last);
  WriteApng(path, frames, o.frame_delay_ms);
  if (frames_written) *frames_written = static_cast<int>(frames.size());
  return result;
}

std::vector<int> MostCollidingEpisodes(const RunResult& run, int n) {
  std::vector<const EpisodeResult*> order;
  for (const EpisodeResult& e : run.episodes) order.push_back(&e);
  std::stable_sort(order.begin(), order.end(), [](const EpisodeResult* a, const EpisodeResult* b) {
    return a->metrics.collisions > b->metrics.collisions;
  });
  std::vector<int> ids;
  for (int i = 0; i < n && i < static_cast<int>(order.size()); ++i) {
    ids.push_back(order[i]->episode_id);
  }
  return ids;
}

}  // namespace safevln
