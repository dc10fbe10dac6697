#pragma once

// numpy arrays of what the libraries hold, shared by the bindings: a grid's cells and a map's
// distances at points.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <pybind11/numpy.h>

#include "common/error.h"
#include "common/map_view.h"
#include "mapping/esdf.h"

namespace warmstart::python {

namespace py = pybind11;

// A grid's cell values as an array: (ny, nx) for 2D maps, (nz, ny, nx) for 3D (index [k][j][i]).
template <class T, class Values>
py::array_t<T> GridArray(const mapping::EsdfMap& map, const Values& values) {
  const Eigen::Vector3i n = map.geometry().size_cells;
  const std::vector<py::ssize_t> shape = map.geometry().is_2d()
                                             ? std::vector<py::ssize_t>{n.y(), n.x()}
                                             : std::vector<py::ssize_t>{n.z(), n.y(), n.x()};
  py::array_t<T> out(shape);
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

// The map's distance at each row of `points` (N x 3; with `plane_z`, N x 2 too, on z = plane_z),
// metres, computed with the GIL released. `what` names the call in the error for a wrong shape.
inline py::array_t<double> MapDistances(const MapView& map, const Eigen::MatrixXd& points,
                                        std::optional<double> plane_z, const std::string& what) {
  if (points.cols() != 3 && !(plane_z && points.cols() == 2)) {
    throw InputError(what + ": points: expected an N x 3" + (plane_z ? " (or N x 2)" : "") +
                     " array, got N x " + std::to_string(points.cols()));
  }
  py::array_t<double> distances(points.rows());
  double* out = distances.mutable_data();
  py::gil_scoped_release release;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Eigen::Vector3d p(points(i, 0), points(i, 1),
                            points.cols() == 3 ? points(i, 2) : *plane_z);
    out[i] = map.Distance(p, nullptr);
  }
  return distances;
}

}  // namespace warmstart::python
