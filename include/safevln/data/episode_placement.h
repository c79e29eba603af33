// Episodes checked against their scenes: a start or goal outside the scene's mesh or off its
// navmesh is an episode no agent can be scored on (the simulator would start it in mid-air or
// measure distances to a goal it can never reach), so it is reported before anything runs.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "safevln/data/episode.h"
#include "safevln/data/schema.h"

namespace safevln {

struct PlacementTolerance {
  float bounds_margin_m = 1.0f;  // around the mesh's bounding box
  // From the nearest navmesh point (habitat snaps within the same distances).
  float max_horizontal_offset_m = 0.5f;
  float max_vertical_offset_m = 1.0f;
};

struct SceneFiles {
  std::string mesh;
  std::string navmesh;  // used when it exists, else the navmesh is built from the mesh
};
using SceneFilesFn = std::function<SceneFiles(const std::string& scene_id)>;

// Problems of the start and goal positions of file.episodes[i] for every i in `which`, one
// SchemaError (file `path`) per position: outside the mesh's bounds grown by the margin, no
// navmesh within reach, or too far from the nearest navmesh point. Each scene is loaded once; a
// missing scene file is one problem (field scene_id, file = the scene path). Loader errors on a
// bad scene propagate as InputError.
std::vector<SchemaError> CheckEpisodePlacement(const EpisodeFile& file,
                                               const std::vector<size_t>& which,
                                               const std::string& path,
                                               const SceneFilesFn& scene_files,
                                               const PlacementTolerance& tolerance = {});

}  // namespace safevln
