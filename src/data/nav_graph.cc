#include "safevln/data/nav_graph.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "py_json.h"
#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/printable.h"

namespace safevln {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

Vec3f PoseTranslation(const std::array<double, 16>& pose) {
  return MatterportToHabitat(Vec3f(static_cast<float>(pose[3]), static_cast<float>(pose[7]),
                                   static_cast<float>(pose[11])));
}

class ViewpointParser {
 public:
  ViewpointParser(const std::string& file, int index, int n) : file_(file), index_(index), n_(n) {}

  Viewpoint Parse(const json& j) {
    if (!j.is_object()) Fail("", std::string("expected an object, got ") + j.type_name());
    Viewpoint v;
    const json& id = Get(j, "image_id");
    if (!id.is_string()) Fail("image_id", "expected a string, got " + std::string(id.type_name()));
    v.image_id = id.get<std::string>();
    const json& pose = Get(j, "pose");
    if (!pose.is_array() || pose.size() != 16) Fail("pose", "expected 16 numbers (row-major 4x4)");
    for (size_t k = 0; k < 16; ++k) {
      if (!pose[k].is_number() || !std::isfinite(pose[k].get<double>())) {
        Fail("pose[" + std::to_string(k) + "]",
             "expected a finite number, got " + PrintableExcerpt(pose[k].dump()));
      }
      v.pose[k] = pose[k].get<double>();
    }
    v.position = PoseTranslation(v.pose);
    const json& inc = Get(j, "included");
    if (!inc.is_boolean())
      Fail("included", "expected a boolean, got " + PrintableExcerpt(inc.dump()));
    v.included = inc.get<bool>();
    v.unobstructed = Flags(Get(j, "unobstructed"), "unobstructed");
    v.visible = Flags(Get(j, "visible"), "visible");
    if (const auto it = j.find("height"); it != j.end()) {
      if (!it->is_number() || !std::isfinite(it->get<double>())) {
        Fail("height", "expected a finite number, got " + PrintableExcerpt(it->dump()));
      }
      v.height = it->get<double>();
    }
    return v;
  }

 private:
  [[noreturn]] void Fail(const std::string& field, const std::string& problem) const {
    ThrowInput(file_, "viewpoint " + std::to_string(index_) + (field.empty() ? "" : ": " + field),
               problem);
  }

  const json& Get(const json& j, const char* key) const {
    const auto it = j.find(key);
    if (it == j.end()) Fail(key, "missing field");
    return *it;
  }

  // [bool x N] -> ascending indices of the true entries.
  std::vector<int> Flags(const json& a, const char* field) const {
    if (!a.is_array() || static_cast<int>(a.size()) != n_) {
      Fail(field, "expected " + std::to_string(n_) + " booleans (one per viewpoint), got " +
                      (a.is_array() ? std::to_string(a.size()) : std::string(a.type_name())));
    }
    std::vector<int> out;
    for (int k = 0; k < n_; ++k) {
      if (!a[static_cast<size_t>(k)].is_boolean()) {
        Fail(std::string(field) + "[" + std::to_string(k) + "]", "expected a boolean");
      }
      if (a[static_cast<size_t>(k)].get<bool>()) out.push_back(k);
    }
    return out;
  }

  const std::string& file_;
  int index_;
  int n_;
};

ordered_json FlagsToJson(const std::vector<int>& idx, int n) {
  std::vector<bool> flags(static_cast<size_t>(n), false);
  for (int k : idx) {
    SAFEVLN_CHECK(k >= 0 && k < n);
    flags[static_cast<size_t>(k)] = true;
  }
  ordered_json a = ordered_json::array();
  for (bool f : flags) a.push_back(f);
  return a;
}

// Integral pose entries (the 0, 0, 0, 1 bottom row) are written as integers like the originals.
ordered_json PoseNumber(double v) {
  if (v == std::floor(v) && std::abs(v) < 1e9 && !(v == 0.0 && std::signbit(v))) {
    return static_cast<long long>(v);
  }
  return v;
}

}  // namespace

bool Viewpoint::operator==(const Viewpoint& o) const {
  return image_id == o.image_id && position == o.position && included == o.included &&
         unobstructed == o.unobstructed && visible == o.visible && height == o.height &&
         pose == o.pose;
}

std::optional<int> NavGraph::Find(const std::string& image_id) const {
  for (int i = 0; i < size(); ++i) {
    if (viewpoints[static_cast<size_t>(i)].image_id == image_id) return i;
  }
  return std::nullopt;
}

int NavGraph::NumUnobstructedEdges() const {
  int n = 0;
  for (int i = 0; i < size(); ++i) {
    for (int k : viewpoints[static_cast<size_t>(i)].unobstructed) n += k > i;
  }
  return n;
}

NavGraph NavGraphFromJson(const json& doc, const std::string& file) {
  if (!doc.is_array()) {
    ThrowInput(file, "", std::string("expected an array of viewpoints, got ") + doc.type_name());
  }
  NavGraph g;
  const int n = static_cast<int>(doc.size());
  for (int i = 0; i < n; ++i) {
    g.viewpoints.push_back(ViewpointParser(file, i, n).Parse(doc[static_cast<size_t>(i)]));
  }
  return g;
}

NavGraph ReadNavGraph(const std::string& path) {
  return NavGraphFromJson(ReadJsonFile(path), path);
}

std::string NavGraphToText(const NavGraph& graph) {
  const int n = graph.size();
  ordered_json doc = ordered_json::array();
  for (const Viewpoint& v : graph.viewpoints) {
    std::array<double, 16> pose = v.pose;
    if (PoseTranslation(pose) != v.position) {
      const Vec3f m = HabitatToMatterport(v.position);
      pose[3] = detail::Widen(m.x());
      pose[7] = detail::Widen(m.y());
      pose[11] = detail::Widen(m.z());
    }
    ordered_json j;
    j["image_id"] = v.image_id;
    j["pose"] = ordered_json::array();
    for (double p : pose) j["pose"].push_back(PoseNumber(p));
    j["included"] = v.included;
    j["visible"] = FlagsToJson(v.visible, n);
    j["unobstructed"] = FlagsToJson(v.unobstructed, n);
    if (v.height) j["height"] = *v.height;
    doc.push_back(std::move(j));
  }
  return detail::DumpPython(doc, /*compact=*/true);
}

void WriteNavGraph(const std::string& path, const NavGraph& graph) {
  WriteFileAtomic(path, NavGraphToText(graph));
}

std::optional<int> NearestViewpoint(const NavGraph& graph, const Vec3f& p, float max_horizontal) {
  std::optional<int> best;
  float best_d2 = max_horizontal * max_horizontal;
  for (int i = 0; i < graph.size(); ++i) {
    const Vec3f& q = graph.viewpoints[static_cast<size_t>(i)].position;
    const float dx = q.x() - p.x(), dz = q.z() - p.z();
    const float d2 = dx * dx + dz * dz;
    if (d2 <= best_d2 && (!best || d2 < best_d2)) {  // ties keep the lower index
      best = i;
      best_d2 = d2;
    }
  }
  return best;
}

}  // namespace safevln
