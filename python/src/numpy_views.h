// NumPy views of safevln's arrays. Images are returned without copying: each array is a view of
// the image's own buffer and keeps the object that owns it alive. The 120 x 12 grids are small
// and copied.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <vector>

#include "safevln/core/image.h"
#include "safevln/core/math.h"
#include "safevln/sensors/polar_grid.h"

namespace safevln::python {

namespace py = pybind11;

// (H, W) or (H, W, C) view of `image`, whose memory `owner` keeps alive.
template <typename T>
py::array ImageView(const Image<T>& image, py::handle owner) {
  std::vector<py::ssize_t> shape = {image.height, image.width};
  if (image.channels > 1) shape.push_back(image.channels);
  return py::array_t<T>(shape, image.data.data(), owner);
}

// One view per image, all sharing `owner`.
template <typename T>
py::list ImageViews(const std::vector<Image<T>>& images, py::handle owner) {
  py::list out;
  for (const Image<T>& image : images) out.append(ImageView(image, owner));
  return out;
}

// A (120, 12) float32 array of the grid (a copy).
py::array_t<float> GridToArray(const PolarGrid& grid);
// The grid from a (120, 12) array of any real dtype; throws InputError naming `what` otherwise.
PolarGrid GridFromArray(const py::handle& array, const std::string& what);

// Single-channel float images from a sequence of (H, W) arrays, all of one size; throws
// InputError naming `what` otherwise.
std::vector<ImageF> DepthViewsFromArrays(const py::handle& views, const std::string& what);

// A 3-vector (any sequence of 3 finite numbers); throws InputError naming `what`.
Vec3f Vec3FromPython(const py::handle& value, const std::string& what);
py::array_t<float> Vec3ToArray(const Vec3f& v);

}  // namespace safevln::python
