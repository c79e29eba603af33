#include "safevln/agent/scene_rollouts.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <mutex>
#include <thread>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/progress.h"
#include "safevln/core/rng.h"
#include "safevln/scene/loader.h"

namespace safevln {
namespace {

constexpr float kSuccessDistanceM = 3.0f;

std::string NavMeshPathOf(const std::string& mesh) {
  return mesh.substr(0, mesh.find_last_of('.')) + ".navmesh";
}

}  // namespace

void ForEachEpisodeByScene(const std::vector<Episode>& episodes, const std::string& scenes_dir,
                           bool build_navmesh, const SimConfig& sim, int threads, bool progress,
                           const std::function<void(Simulator&, size_t)>& fn) {
  std::map<std::string, std::vector<size_t>> by_scene;
  for (size_t i = 0; i < episodes.size(); ++i) by_scene[episodes[i].scene_id].push_back(i);
  std::vector<std::pair<std::string, std::vector<size_t>>> items(by_scene.begin(), by_scene.end());
  for (const auto& [scene, idx] : items) {
    if (!FileExists(scenes_dir + "/" + scene)) {
      ThrowInput(scenes_dir + "/" + scene, "scene_id", "scene file not found");
    }
  }
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mu;
  ProgressBar bar("rollouts", episodes.size(), progress);
  auto worker = [&] {
    try {
      for (size_t i = next++; i < items.size() && !error; i = next++) {
        const std::string mesh_path = scenes_dir + "/" + items[i].first;
        const Mesh mesh = LoadMesh(mesh_path);
        Simulator s(mesh,
                    build_navmesh ? NavMesh::Build(mesh) : NavMesh::Load(NavMeshPathOf(mesh_path)),
                    sim);
        for (size_t k : items[i].second) {
          fn(s, k);
          bar.Advance();
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mu);
      if (!error) error = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  const int n = std::max(1, std::min<int>(threads, static_cast<int>(items.size())));
  for (int t = 0; t < n; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  bar.Finish();
}

std::vector<Episode> RoundEpisodes(const EpisodeFile& train, int count, uint64_t seed) {
  std::vector<Episode> eps = train.episodes;
  std::sort(eps.begin(), eps.end(),
            [](const Episode& a, const Episode& b) { return a.episode_id < b.episode_id; });
  if (count <= 0 || count >= static_cast<int>(eps.size())) return eps;
  Rng rng(seed);
  for (size_t i = eps.size(); i > 1; --i) std::swap(eps[i - 1], eps[rng.UniformInt(i)]);
  eps.resize(static_cast<size_t>(count));
  std::sort(eps.begin(), eps.end(),
            [](const Episode& a, const Episode& b) { return a.episode_id < b.episode_id; });
  return eps;
}

bool RolloutSucceeded(const Simulator& sim, const Episode& e) {
  const Vec3f goal = e.goals.front().position;
  float d = sim.navmesh().GeodesicDistance(sim.state().position, goal);
  if (!std::isfinite(d)) d = (sim.state().position - goal).norm();
  return d < kSuccessDistanceM;
}

}  // namespace safevln
