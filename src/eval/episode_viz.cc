#include "safevln/eval/episode_viz.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/eval/step_recorder.h"
#include "safevln/scene/loader.h"

namespace safevln {
namespace {

const Rgb kGraph{150, 150, 150}, kReference{40, 90, 230}, kTrajectory{250, 140, 0};
const Rgb kCollision{220, 0, 0}, kReselection{130, 0, 200}, kObstacle{200, 0, 200};
const Rgb kStart{20, 150, 40}, kGoal{255, 200, 0}, kGoalDark{150, 100, 0};
const Rgb kBlack{0, 0, 0}, kWhite{255, 255, 255}, kFloor{170, 220, 170};

// Graph viewpoints are camera centres; draw them on the floor of the episode.
Vec3f Floor(const Vec3f& p, float floor_y) { return Vec3f(p.x(), floor_y, p.z()); }

std::vector<Point2> Star(Point2 c, double r) {
  std::vector<Point2> pts;
  for (int i = 0; i < 10; ++i) {
    const double a = -kPi / 2 + i * kPi / 5, rr = i % 2 ? 0.45 * r : r;
    pts.push_back({c.x + rr * std::cos(a), c.y + rr * std::sin(a)});
  }
  return pts;
}

std::vector<Point2> Diamond(Point2 c, double r) {
  return {{c.x, c.y - r}, {c.x + r, c.y}, {c.x, c.y + r}, {c.x - r, c.y}};
}

std::vector<Point2> CirclePoints(Point2 c, double r) {
  std::vector<Point2> pts;
  for (int i = 0; i <= 96; ++i) {
    pts.push_back({c.x + r * std::cos(2 * kPi * i / 96), c.y + r * std::sin(2 * kPi * i / 96)});
  }
  return pts;
}

// Marker shapes, shared by the map and the legend so that they look the same.
void StartMarker(Canvas& c, Point2 p, int u) {
  c.Circle(p, 7.0 * u, {kStart, kWhite, 1.5 * u});
  c.Text(p.x + 0.5 * u, p.y - 3.5 * u, "S", kWhite, u, TextAnchor::kMiddle);
}
void GoalMarker(Canvas& c, Point2 p, int u) {
  c.Polygon(Star(p, 9.0 * u), {kGoal, kBlack, 1.0 * u});
}
void CollisionMarker(Canvas& c, Point2 p, int u) {
  c.Circle(p, 3.0 * u, {kCollision, kWhite, 0.75 * u});
}
void ReselectionMarker(Canvas& c, Point2 p, int u) {
  c.Polygon(Diamond(p, 5.0 * u), {kReselection, kWhite, 1.0 * u});
}
void EndMarker(Canvas& c, Point2 p, int u) {
  c.Rect(p.x - 4.0 * u, p.y - 4.0 * u, 8.0 * u, 8.0 * u, {kBlack, kWhite, 1.0 * u});
}

std::string Plural(int n, const std::string& word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

// Largest text size <= preferred at which `text` fits `width_px` (at least 1).
int FitTextSize(const std::string& text, int width_px, int preferred) {
  int size = preferred;
  while (size > 1 && Canvas::TextWidth(text, size) > width_px) --size;
  return size;
}

struct LegendEntry {
  std::string label;
  std::function<void(Canvas&, Point2, int)> symbol;
};

std::vector<LegendEntry> LegendEntries(const EpisodeDrawing& d, float radius_m) {
  const EpisodeTrace& t = d.result->trace;
  const int hits = static_cast<int>(std::count(t.collided.begin(), t.collided.end(), true));
  char radius[64];
  std::snprintf(radius, sizeof(radius), "success radius (%.3g m)", radius_m);
  return {
      {"start", StartMarker},
      {"goal", GoalMarker},
      {radius,
       [](Canvas& c, Point2 p, int u) {
         c.Polyline({{p.x - 10.0 * u, p.y}, {p.x + 10.0 * u, p.y}}, kGoalDark, 1.5 * u, 3.0 * u);
       }},
      {"reference path",
       [](Canvas& c, Point2 p, int u) {
         c.Polyline({{p.x - 10.0 * u, p.y}, {p.x + 10.0 * u, p.y}}, kReference, 2.0 * u, 4.0 * u);
       }},
      {"trajectory",
       [](Canvas& c, Point2 p, int u) {
         c.Line({p.x - 10.0 * u, p.y}, {p.x + 10.0 * u, p.y}, kTrajectory, 2.0 * u);
       }},
      {"colliding step (" + std::to_string(hits) + ")", CollisionMarker},
      {"re-selection (" + std::to_string(d.reselection_steps.size()) + ")", ReselectionMarker},
      {"dynamic obstacle (" + std::to_string(t.obstacles.size()) + ", to scale)",
       [](Canvas& c, Point2 p, int u) {
         c.Circle(p, 5.0 * u, {kObstacle, kBlack, 1.0 * u});
       }},
      {"end point", EndMarker},
      {"navigation graph",
       [](Canvas& c, Point2 p, int u) {
         c.Line({p.x - 10.0 * u, p.y}, {p.x + 10.0 * u, p.y}, kGraph, 1.0 * u);
         c.Circle({p.x - 10.0 * u, p.y}, 2.0 * u, {kGraph, {}, 1});
         c.Circle({p.x + 10.0 * u, p.y}, 2.0 * u, {kGraph, {}, 1});
       }},
      {"navigable floor",
       [](Canvas& c, Point2 p, int u) {
         c.Rect(p.x - 10.0 * u, p.y - 5.0 * u, 20.0 * u, 10.0 * u, {kFloor, kBlack, 1.0});
       }},
  };
}

int LegendWidth(const std::vector<LegendEntry>& entries, int u) {
  int w = 0;
  for (const LegendEntry& e : entries) w = std::max(w, Canvas::TextWidth(e.label, u));
  return w + 34 * u;
}

void DrawLegend(Canvas& c, const std::vector<LegendEntry>& entries, int x, int y, int u) {
  c.Text(x, y, "Legend", kBlack, u);
  for (size_t i = 0; i < entries.size(); ++i) {
    const double cy = y + 24.0 * u + 20.0 * u * i;
    entries[i].symbol(c, {x + 11.0 * u, cy}, u);
    c.Text(x + 28.0 * u, cy - 3.5 * u, entries[i].label, kBlack, u);
  }
}

void DrawScaleBar(Canvas& c, const ScaleBar& bar, int x, int y, int u) {
  c.Rect(x, y, bar.pixels, 4.0 * u, {kBlack, {}, 1});
  c.Rect(x, y - 3.0 * u, 1.0 * u, 10.0 * u, {kBlack, {}, 1});
  c.Rect(x + bar.pixels - u, y - 3.0 * u, 1.0 * u, 10.0 * u, {kBlack, {}, 1});
  char label[32];
  std::snprintf(label, sizeof(label), "%g m", bar.metres);
  c.Text(x + bar.pixels + 8.0 * u, y - 2.0 * u, label, kBlack, u);
}

std::string TitleLine(const EpisodeDrawing& d, const EpisodeFigureOptions& o) {
  std::string s = "Episode " + std::to_string(d.episode->episode_id);
  if (!o.run_label.empty()) s += " - " + o.run_label;
  return s;
}

std::string NumbersLine(const EpisodeDrawing& d) {
  const EpisodeMetrics& m = d.result->metrics;
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%s | NE %.2f m | %s in %s (N-C %.1f%%) | %s",
                m.success > 0 ? "success" : "no success", m.distance_to_goal,
                Plural(static_cast<int>(m.collisions), "collision").c_str(),
                Plural(static_cast<int>(m.steps), "step").c_str(), 100.0 * m.collision_rate,
                Plural(static_cast<int>(d.reselection_steps.size()), "re-selection").c_str());
  return buf;
}

}  // namespace

void EpisodeFigureOptions::Validate() const {
  if (width_px < 300 || width_px > 8000) ThrowInput("", "--width", "must be in [300, 8000] px");
  if (!(dpi >= 10 && dpi <= 2400)) ThrowInput("", "--dpi", "must be in [10, 2400]");
}

Point2 MapPlacement::ToCanvas(const Vec3f& world) const {
  const Vec2f p = map->ToPixel(world);
  return {map_x + p.x(), map_y + p.y()};
}

TopDownMap EpisodeBaseMap(const RayScene& scene, const NavMesh& navmesh, const Mesh& mesh,
                          const Episode& episode, float metres_per_pixel) {
  // Cut the view just above the episode's floor so other storeys do not hide it.
  Aabb bounds = mesh.Bounds();
  bounds.min.y() = episode.start_position.y() - 0.5f;
  return RenderTopDown(scene, navmesh, bounds, metres_per_pixel, 2.7f);
}

void DrawEpisodeMarks(Canvas& c, const MapPlacement& at, const NavGraph& graph,
                      const EpisodeDrawing& d, float success_radius_m, int num_actions, int u) {
  const Episode& e = *d.episode;
  const EpisodeTrace& t = d.result->trace;
  const float floor_y = e.start_position.y();
  for (const Viewpoint& v : graph.viewpoints) {
    for (int j : v.unobstructed) {
      if (j < 0 || j >= static_cast<int>(graph.viewpoints.size())) continue;
      c.Line(at.ToCanvas(Floor(v.position, floor_y)),
             at.ToCanvas(Floor(graph.viewpoints[j].position, floor_y)), kGraph, 1.0 * u);
    }
  }
  for (const Viewpoint& v : graph.viewpoints) {
    c.Circle(at.ToCanvas(Floor(v.position, floor_y)), 2.0 * u, {kGraph, {}, 1});
  }
  const double px_per_m = 1.0 / at.map->metres_per_pixel;
  if (!e.goals.empty()) {
    c.Polyline(CirclePoints(at.ToCanvas(e.goals.front().position), success_radius_m * px_per_m),
               kGoalDark, 1.5 * u, 3.0 * u);
  }
  std::vector<Point2> ref;
  for (const Vec3f& p : e.reference_path) ref.push_back(at.ToCanvas(p));
  c.Polyline(ref, kReference, 2.0 * u, 4.0 * u);
  const int n = std::clamp(num_actions, 0, static_cast<int>(t.collided.size()));
  std::vector<Point2> path;
  for (int i = 0; i <= n && i < static_cast<int>(t.positions.size()); ++i) {
    path.push_back(at.ToCanvas(t.positions[i]));
  }
  c.Polyline(path, kTrajectory, 2.0 * u);
  for (const NavObstacle& o : t.obstacles) {
    if (o.shape != NavObstacle::Shape::kCylinder) continue;
    c.Circle(at.ToCanvas(o.base_center), o.radius * px_per_m, {kObstacle, kBlack, 1.0});
  }
  for (int i = 0; i < n; ++i) {
    if (t.collided[i]) CollisionMarker(c, at.ToCanvas(t.positions[i + 1]), u);
  }
  for (int i : d.reselection_steps) {
    if (i < n && i < static_cast<int>(t.positions.size())) {
      ReselectionMarker(c, at.ToCanvas(t.positions[i]), u);
    }
  }
  StartMarker(c, at.ToCanvas(e.start_position), u);
  if (!e.goals.empty()) GoalMarker(c, at.ToCanvas(e.goals.front().position), u);
  if (!path.empty()) EndMarker(c, path.back(), u);
}

Canvas DrawEpisodeFigure(const RayScene& scene, const NavMesh& navmesh, const Mesh& mesh,
                         const NavGraph& graph, const EpisodeDrawing& d,
                         const EpisodeFigureOptions& o, EpisodeFigureLayout* layout) {
  const int u = o.width_px >= 900 ? 2 : 1;  // text and marker unit
  const int margin = 10 * u;
  const std::vector<LegendEntry> legend = LegendEntries(d, o.success_radius_m);
  const int legend_w = LegendWidth(legend, u);
  const int map_w = std::max(100, o.width_px - legend_w - 4 * margin);
  const Aabb bounds = mesh.Bounds();
  // The map takes the width left of the legend, and is at most 1.25 times as high as wide.
  const float mpp = std::max({1e-3f, bounds.Size().x() / static_cast<float>(map_w),
                              bounds.Size().z() / (1.25f * static_cast<float>(map_w))});
  const TopDownMap map = EpisodeBaseMap(scene, navmesh, mesh, *d.episode, mpp);
  const std::string title = TitleLine(d, o), numbers = NumbersLine(d);
  const int title_size = FitTextSize(title, o.width_px - 2 * margin, u + 1);
  const int numbers_size = FitTextSize(numbers, o.width_px - 2 * margin, u);
  const int title_h =
      margin + Canvas::TextHeight(title_size) + 4 * u + Canvas::TextHeight(numbers_size) + margin;
  const int legend_h = 24 * u + 20 * u * static_cast<int>(legend.size());
  const int scale_band = 30 * u;
  const int height = title_h + std::max(map.image.height + scale_band, legend_h) + margin;
  Canvas c(o.width_px, height);
  c.Text(margin, margin, title, kBlack, title_size);
  c.Text(margin, margin + Canvas::TextHeight(title_size) + 4 * u, numbers, kBlack, numbers_size);
  const MapPlacement at{&map, margin, title_h};
  c.Image(at.map_x, at.map_y, map.image);
  c.SetClip(at.map_x, at.map_y, map.image.width, map.image.height);
  DrawEpisodeMarks(c, at, graph, d, o.success_radius_m,
                   static_cast<int>(d.result->trace.collided.size()), u);
  c.ClearClip();
  c.Rect(at.map_x, at.map_y, map.image.width, map.image.height, {{}, kBlack, 1.0});
  const ScaleBar bar = ChooseScaleBar(mpp, 0.2 * map.image.width);
  const int bar_y = at.map_y + map.image.height + 14 * u;
  DrawScaleBar(c, bar, at.map_x, bar_y, u);
  DrawLegend(c, legend, at.map_x + map.image.width + 2 * margin, title_h, u);
  if (layout) *layout = {at.map_x, at.map_y, mpp, bar, at.map_x, bar_y};
  return c;
}

EpisodeSceneFiles LoadEpisodeScene(const SceneResolver& scenes, const std::string& scene_id) {
  const std::string mesh_path = scenes.MeshPath(scene_id);
  Mesh mesh = LoadMesh(mesh_path);
  NavMesh nav = FileExists(scenes.NavMeshPath(scene_id))
                    ? NavMesh::Load(scenes.NavMeshPath(scene_id))
                    : NavMesh::Build(mesh);
  const std::string stem = mesh_path.substr(0, mesh_path.find_last_of('.'));
  NavGraph graph = FileExists(stem + "_connectivity.json")
                       ? ReadNavGraph(stem + "_connectivity.json")
                       : NavGraph();
  return {std::move(mesh), std::move(nav), std::move(graph)};
}

const Episode& FindEpisode(const EpisodeFile& file, int episode_id) {
  for (const Episode& e : file.episodes) {
    if (e.episode_id == episode_id) return e;
  }
  ThrowInput("", "episode_id", "no episode with id " + std::to_string(episode_id));
}

EpisodeResult RunSingleEpisode(const EpisodeFile& file, const Episode& episode,
                               const GroundTruth* gt, const SceneResolver& scenes,
                               const AgentFactory& make_agent, const RunConfig& config) {
  EpisodeFile one;
  one.vocab = file.vocab;
  one.episodes = {episode};
  RunConfig cfg = config;
  cfg.num_threads = 1;
  cfg.progress = false;
  cfg.max_episodes = -1;
  cfg.done = nullptr;
  cfg.on_finished = nullptr;
  return RunEpisodes(one, gt, scenes, make_agent, cfg).episodes[0];
}

EpisodeResult VisualizeEpisode(const EpisodeFile& file, int episode_id, const GroundTruth* gt,
                               const SceneResolver& scenes, const AgentFactory& make_agent,
                               const RunConfig& config, const EpisodeFigureOptions& options,
                               const std::string& path) {
  options.Validate();
  const Episode& episode = FindEpisode(file, episode_id);
  auto recording = std::make_shared<StepRecording>();
  const EpisodeResult result =
      RunSingleEpisode(file, episode, gt, scenes, RecordingFactory(make_agent, recording), config);
  const EpisodeSceneFiles files = LoadEpisodeScene(scenes, episode.scene_id);
  const RayScene scene(files.mesh);
  const EpisodeDrawing drawing{&episode, &result, recording->ReselectionSteps()};
  WriteFigure(path,
              DrawEpisodeFigure(scene, files.navmesh, files.mesh, files.graph, drawing, options),
              options.format, options.dpi);
  return result;
}

}  // namespace safevln
