#include "safevln/data/point_goal_episodes.h"

#include "benchmark_internal.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/data/vocab.h"
#include "safevln/scene/loader.h"
#include "safevln/sim/point_episode.h"

namespace safevln {

void PointGoalConfig::Validate() const {
  if (count < 1) throw ConfigError("episodes.count", "must be >= 1");
  if (!(min_geodesic_m > 0 && max_geodesic_m >= min_geodesic_m)) {
    throw ConfigError("episodes.geodesic", "need 0 < min <= max");
  }
}

PointGoalSet GeneratePointGoalEpisodes(const std::string& mesh_path, const std::string& scene_id,
                                       const PointGoalConfig& cfg) {
  cfg.Validate();
  const Mesh mesh = LoadMesh(mesh_path);
  const std::string nav_path = mesh_path.substr(0, mesh_path.find_last_of('.')) + ".navmesh";
  NavMesh nav = [&] {
    if (FileExists(nav_path)) return NavMesh::Load(nav_path);
    try {
      return NavMesh::Build(mesh);
    } catch (const InputError& e) {
      throw InputError(mesh_path, e.field(), e.problem());
    }
  }();
  Simulator sim(mesh, std::move(nav));
  PointGoalSet out;
  out.episodes.vocab = BuildVocab({cfg.instruction});
  const std::vector<int> tokens = InstructionTokens(out.episodes.vocab, cfg.instruction);
  for (int i = 0; i < cfg.count; ++i) {
    Rng rng(DeriveSeed(cfg.seed, static_cast<uint64_t>(i)));
    const auto p = SamplePointEpisode(sim.navmesh(), rng, cfg.min_geodesic_m, cfg.max_geodesic_m);
    if (!p) {
      ThrowInput(mesh_path, "navmesh",
                 "no start/goal pair with a geodesic in [" + std::to_string(cfg.min_geodesic_m) +
                     ", " + std::to_string(cfg.max_geodesic_m) + "] m on the largest island");
    }
    Episode e;
    e.episode_id = i;
    e.trajectory_id = i;
    e.scene_id = scene_id;
    e.start_position = p->start;
    e.start_rotation = QuatFromYaw(p->start_yaw_rad);
    e.goals = {{p->goal, 3.0f}};
    e.instruction = {cfg.instruction, tokens};
    e.reference_path = p->shortest_path;
    e.geodesic_distance = p->geodesic_m;
    out.gt[i] = benchmark_internal::OracleGroundTruth(sim, e.start_position, e.start_rotation,
                                                      {e.start_position, e.goals[0].position},
                                                      FollowerConfig());
    out.episodes.episodes.push_back(std::move(e));
  }
  return out;
}

}  // namespace safevln
