// Labelled RGB views for the RGB encoder's pretraining.
#include "safevln/nn/rgb_data.h"

#include <algorithm>
#include <map>
#include <set>

#include "safevln/core/error.h"
#include "safevln/core/progress.h"
#include "safevln/core/rng.h"
#include "safevln/render/panorama.h"

namespace safevln {

void RgbDataConfig::Validate() const {
  if (resolution < 8 || resolution > 512) throw ConfigError("rgb_data.resolution", "8..512");
  if (panoramas_per_viewpoint < 1) throw ConfigError("rgb_data.panoramas_per_viewpoint", ">= 1");
  if (views_per_viewpoint < 1 || views_per_viewpoint > 12) {
    throw ConfigError("rgb_data.views_per_viewpoint", "1..12");
  }
  if (!(min_pixel_fraction >= 0 && min_pixel_fraction < 1)) {
    throw ConfigError("rgb_data.min_pixel_fraction", "[0, 1)");
  }
}

std::vector<RgbHouse> LoadRgbHouses(const std::string& root, const std::string& split,
                                    int max_houses) {
  std::vector<RgbHouse> out;
  for (WaypointHouse& h : LoadBenchmarkHouses(root, split, max_houses)) {
    RgbHouse r;
    r.semantics = ReadSceneSemantics(root + "/scenes/" + h.name + "/" + h.name + ".semantic.json");
    r.house = std::move(h);
    out.push_back(std::move(r));
  }
  return out;
}

void CollectRgbLabels(const std::vector<RgbHouse>& houses, std::vector<std::string>* objects,
                      std::vector<std::string>* rooms) {
  std::set<std::string> o, r;
  for (const RgbHouse& h : houses) {
    for (const std::string& c : h.house.mesh.class_names) {
      if (!IsStructuralClass(c)) o.insert(c);
    }
    for (const Room& room : h.semantics.rooms) r.insert(room.type);
  }
  objects->assign(o.begin(), o.end());
  rooms->assign(r.begin(), r.end());
}

namespace {

// Mesh class id -> label index (-1 for structural or unknown classes).
std::vector<int> ClassMap(const Mesh& mesh, const std::vector<std::string>& labels) {
  std::map<std::string, int> index;
  for (size_t i = 0; i < labels.size(); ++i) index[labels[i]] = static_cast<int>(i);
  std::vector<int> out(mesh.class_names.size(), -1);
  for (size_t c = 0; c < mesh.class_names.size(); ++c) {
    auto it = index.find(mesh.class_names[c]);
    if (it != index.end()) out[c] = it->second;
  }
  return out;
}

RgbLabelSample MakeSample(const ImageU8& rgb, const ImageI32& cls, const std::vector<int>& map,
                          int num_objects, int room, float min_fraction) {
  RgbLabelSample s;
  s.rgb = rgb.data;
  s.room = room;
  std::vector<int> count(static_cast<size_t>(num_objects), 0);
  for (int32_t c : cls.data) {
    if (c >= 0 && c < static_cast<int32_t>(map.size()) && map[c] >= 0) ++count[map[c]];
  }
  const double min_px = min_fraction * static_cast<double>(cls.data.size());
  s.objects.resize(count.size());
  for (size_t k = 0; k < count.size(); ++k) s.objects[k] = count[k] > 0 && count[k] >= min_px;
  return s;
}

// The room type most of an 8 x 8 grid of the view's hits lie in (-1 when none).
int ViewRoom(const ImageF& depth, const PinholeCamera& cam, const SceneSemantics& sem,
             const std::map<std::string, int>& room_index, const RenderConfig& rc) {
  std::map<int, int> votes;
  constexpr int kGrid = 8;
  for (int gy = 0; gy < kGrid; ++gy) {
    for (int gx = 0; gx < kGrid; ++gx) {
      const int x = (2 * gx + 1) * depth.width / (2 * kGrid);
      const int y = (2 * gy + 1) * depth.height / (2 * kGrid);
      const float d = depth.at(x, y);
      if (d <= 0) continue;
      const float z =
          rc.normalize_depth ? rc.min_depth_m + d * (rc.max_depth_m - rc.min_depth_m) : d;
      const Vec3f pt = cam.position + cam.PixelRay(x, y) * z;
      if (auto r = sem.RoomAt(pt)) {
        auto it = room_index.find(sem.rooms[*r].type);
        if (it != room_index.end()) ++votes[it->second];
      }
    }
  }
  int best = -1, most = 0;
  for (const auto& [room, n] : votes) {
    if (n > most) {
      best = room;
      most = n;
    }
  }
  return best;
}

}  // namespace

std::vector<RgbLabelSample> BuildRgbDataset(const std::vector<RgbHouse>& houses,
                                            const RgbEncoderConfig& labels,
                                            const RgbDataConfig& config, int render_threads,
                                            bool progress) {
  config.Validate();
  PanoramaConfig pano;
  pano.rgb_resolution = config.resolution;
  pano.depth_resolution = config.resolution;
  pano.camera_height_m = config.camera_height_m;
  pano.modalities = kModalityRgb | kModalitySemantic | kModalityDepth;
  pano.render.num_threads = render_threads;
  std::map<std::string, int> room_index;
  for (size_t i = 0; i < labels.room_types.size(); ++i) {
    room_index[labels.room_types[i]] = static_cast<int>(i);
  }
  size_t total = 0;
  for (const auto& h : houses) total += h.house.floor.size();
  ProgressBar bar("rgb data", total, progress);
  std::vector<RgbLabelSample> out;
  for (size_t hi = 0; hi < houses.size(); ++hi) {
    const RgbHouse& h = houses[hi];
    const RayScene scene(h.house.mesh);
    const std::vector<int> map = ClassMap(h.house.mesh, labels.object_classes);
    for (size_t v = 0; v < h.house.floor.size(); ++v) {
      bar.Advance();
      Rng rng(DeriveSeed(DeriveSeed(config.seed, hi), v));
      const Vec3f p = h.house.floor[v];
      int room = -1;
      if (auto r = h.semantics.RoomAt(p)) {
        auto it = room_index.find(h.semantics.rooms[*r].type);
        if (it != room_index.end()) room = it->second;
      }
      for (int pk = 0; pk < config.panoramas_per_viewpoint; ++pk) {
        const float yaw = static_cast<float>(rng.Uniform(-kPi, kPi));
        const Panorama pan = RenderPanorama(scene, p, yaw, pano);
        const auto cams = PanoramaCameras(p, yaw, config.resolution, pano);
        std::vector<int> views(pan.rgb.size());
        for (size_t i = 0; i < views.size(); ++i) views[i] = static_cast<int>(i);
        for (size_t i = views.size(); i > 1; --i) std::swap(views[i - 1], views[rng.UniformInt(i)]);
        const size_t keep = std::min(views.size(), static_cast<size_t>(config.views_per_viewpoint));
        for (size_t k = 0; k < keep; ++k) {
          out.push_back(MakeSample(pan.rgb[views[k]], pan.class_id[views[k]], map,
                                   static_cast<int>(labels.object_classes.size()), room,
                                   config.min_pixel_fraction));
          out.back().view_room =
              ViewRoom(pan.depth[views[k]], cams[views[k]], h.semantics, room_index, pano.render);
        }
      }
    }
  }
  bar.Finish();
  return out;
}

}  // namespace safevln
