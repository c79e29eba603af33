#include "numpy_views.h"

#include <cmath>

#include "safevln/core/error.h"

namespace safevln::python {

py::array_t<float> GridToArray(const PolarGrid& grid) {
  py::array_t<float> out({PolarGrid::kNumHeadings, PolarGrid::kNumRanges});
  std::copy(grid.data.begin(), grid.data.end(), out.mutable_data());
  return out;
}

PolarGrid GridFromArray(const py::handle& array, const std::string& what) {
  const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(array);
  if (!a || a.ndim() != 2 || a.shape(0) != PolarGrid::kNumHeadings ||
      a.shape(1) != PolarGrid::kNumRanges) {
    ThrowInput(what, "shape", "expected a (120, 12) array (120 headings x 12 ranges)");
  }
  PolarGrid g;
  std::copy(a.data(), a.data() + PolarGrid::kSize, g.data.begin());
  for (float v : g.data) {
    if (!std::isfinite(v)) ThrowInput(what, "values", "expected finite numbers");
  }
  return g;
}

std::vector<ImageF> DepthViewsFromArrays(const py::handle& views, const std::string& what) {
  std::vector<ImageF> out;
  const py::sequence seq = py::reinterpret_borrow<py::sequence>(views);
  for (size_t i = 0; i < seq.size(); ++i) {
    const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(seq[i]);
    if (!a || a.ndim() != 2) {
      ThrowInput(what, "view " + std::to_string(i), "expected an (H, W) depth array");
    }
    ImageF img(static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)));
    std::copy(a.data(), a.data() + a.size(), img.data.begin());
    if (!out.empty() && (img.width != out[0].width || img.height != out[0].height)) {
      ThrowInput(what, "view " + std::to_string(i), "every view must have the size of view 0");
    }
    out.push_back(std::move(img));
  }
  if (out.empty()) ThrowInput(what, "views", "expected at least one depth view");
  return out;
}

Vec3f Vec3FromPython(const py::handle& value, const std::string& what) {
  const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a || a.size() != 3) ThrowInput(what, "shape", "expected 3 numbers [x, y, z]");
  const Vec3f v(a.data()[0], a.data()[1], a.data()[2]);
  if (!v.allFinite()) ThrowInput(what, "values", "expected finite numbers");
  return v;
}

py::array_t<float> Vec3ToArray(const Vec3f& v) {
  py::array_t<float> out(3);
  for (int i = 0; i < 3; ++i) out.mutable_data()[i] = v[i];
  return out;
}

}  // namespace safevln::python
