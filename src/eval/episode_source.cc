#include "safevln/eval/episode_source.h"

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/eval/episode_validation.h"

namespace safevln {

EpisodeSourcePaths ResolveEpisodeSource(const EpisodeSourceSpec& spec) {
  EpisodeSourcePaths out;
  out.gt = spec.gt;
  if (!spec.episodes.empty()) {
    out.episodes = spec.episodes;
    out.scenes.scenes_dir = spec.scenes_dir;
    if (out.gt.empty()) {
      const std::string stem = spec.episodes.substr(0, spec.episodes.find(".json"));
      if (FileExists(stem + "_gt.json.gz")) out.gt = stem + "_gt.json.gz";
    }
    return out;
  }
  const std::string stem = spec.data_dir + "/" + spec.split + "/" + spec.split;
  out.episodes = stem + ".json.gz";
  out.scenes.scenes_dir = spec.data_dir;
  if (!FileExists(out.episodes)) {
    ThrowInput(out.episodes, "--split",
               "episode file not found; run `safevln gen benchmark --out " + spec.data_dir +
                   "` first or pass --episodes FILE --scenes-dir DIR");
  }
  if (out.gt.empty() && FileExists(stem + "_gt.json.gz")) out.gt = stem + "_gt.json.gz";
  return out;
}

LoadedEpisodeSource LoadEpisodeSource(const EpisodeSourcePaths& paths, int max_episodes) {
  LoadedEpisodeSource out;
  out.paths = paths;
  out.file = ReadEpisodes(paths.episodes);
  if (!paths.gt.empty()) {
    out.gt = ReadGroundTruth(paths.gt);
    CheckGroundTruthMatches(out.file, paths.episodes, *out.gt, paths.gt);
  }
  CheckEpisodesPlaceable(out.file, paths.episodes, paths.scenes, max_episodes);
  return out;
}

}  // namespace safevln
