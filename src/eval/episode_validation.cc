#include "safevln/eval/episode_validation.h"

#include <algorithm>
#include <numeric>

#include "safevln/core/error.h"
#include "safevln/data/episode_placement.h"

namespace safevln {

void CheckEpisodesPlaceable(const EpisodeFile& file, const std::string& path,
                            const SceneResolver& scenes, int max_episodes) {
  // The selection of RunEpisodes: sorted by id, then the first max_episodes.
  std::vector<size_t> which(file.episodes.size());
  std::iota(which.begin(), which.end(), size_t{0});
  std::sort(which.begin(), which.end(), [&](size_t a, size_t b) {
    return file.episodes[a].episode_id < file.episodes[b].episode_id;
  });
  if (max_episodes >= 0 && which.size() > static_cast<size_t>(max_episodes)) {
    which.resize(static_cast<size_t>(max_episodes));
  }
  const std::vector<SchemaError> problems =
      CheckEpisodePlacement(file, which, path, [&](const std::string& scene_id) {
        return SceneFiles{scenes.MeshPath(scene_id), scenes.NavMeshPath(scene_id)};
      });
  if (problems.empty()) return;
  const SchemaError& p = problems.front();
  if (p.field == "scene_id") {  // the runner's wording for a missing scene
    ThrowInput(p.file, "scene_id",
               "scene file not found (from episode " + std::to_string(p.episode_id) +
                   "; check --scenes-dir)");
  }
  ThrowInput(p.file, p.Where(),
             p.problem + (problems.size() > 1 ? " (" + std::to_string(problems.size() - 1) +
                                                    " more such problems; `safevln data check "
                                                    "--scenes-dir` lists them)"
                                              : ""));
}

}  // namespace safevln
