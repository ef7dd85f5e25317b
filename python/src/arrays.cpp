// SPDX-License-Identifier: BSD-3-Clause
#include "arrays.hpp"

#include <cmath>
#include <cstring>
#include <string>

namespace octoray::python {
namespace {

std::string shape_text(const py::array& array) {
  std::string text = "(";
  for (py::ssize_t axis = 0; axis < array.ndim(); ++axis)
    text += (axis ? ", " : "") + std::to_string(array.shape(axis));
  return text + (array.ndim() == 1 ? ",)" : ")");
}

// Checks dtype (float32 or float64, native byte order) and shape (N, 3).
py::array checked_points(const py::handle& points, const char* what) {
  if (!py::isinstance<py::array>(points) && !py::isinstance<py::sequence>(points))
    throw py::type_error(std::string(what) + ": expected an (N, 3) float32 array, got " +
                         std::string(py::str(py::type::of(points).attr("__name__"))));
  py::array array = py::array::ensure(points);
  if (!array) throw py::error_already_set();
  if (!py::isinstance<py::array_t<float>>(array) && !py::isinstance<py::array_t<double>>(array))
    throw py::type_error(std::string(what) + ": dtype " + std::string(py::str(array.dtype())) +
                         " is not supported; pass float32 (float64 is converted)");
  if (array.ndim() != 2 || array.shape(1) != 3)
    throw py::value_error(std::string(what) + ": expected shape (N, 3), got " + shape_text(array));
  return array;
}

template <typename Point, typename Source>
std::vector<Point> copy_points(const py::array& array) {
  const auto view = array.unchecked<Source, 2>();
  std::vector<Point> points(static_cast<std::size_t>(view.shape(0)));
  for (py::ssize_t i = 0; i < view.shape(0); ++i)
    points[i] = Point(static_cast<typename Point::Scalar>(view(i, 0)), static_cast<typename Point::Scalar>(view(i, 1)),
                      static_cast<typename Point::Scalar>(view(i, 2)));
  return points;
}

// One column pair of rays (origins or directions), straight from the array into the rays.
template <typename Source>
void copy_into_rays(const py::array& array, Eigen::Vector3f Ray::*field, std::vector<Ray>& rays) {
  const auto view = array.unchecked<Source, 2>();
  for (py::ssize_t i = 0; i < view.shape(0); ++i)
    rays[i].*field = Eigen::Vector3f(static_cast<float>(view(i, 0)), static_cast<float>(view(i, 1)), static_cast<float>(view(i, 2)));
}

void copy_into_rays(const py::array& array, Eigen::Vector3f Ray::*field, std::vector<Ray>& rays) {
  if (py::isinstance<py::array_t<double>>(array)) {
    copy_into_rays<double>(array, field, rays);
  } else {
    copy_into_rays<float>(array, field, rays);
  }
}

}  // namespace

std::vector<Ray> to_rays(const py::handle& origins, const py::handle& directions) {
  const py::array from = checked_points(origins, "origins");
  const py::array toward = checked_points(directions, "directions");
  if (from.shape(0) != toward.shape(0))
    throw py::value_error("origins and directions: expected the same number of rows, got " +
                          std::to_string(from.shape(0)) + " and " + std::to_string(toward.shape(0)));
  std::vector<Ray> rays(static_cast<std::size_t>(from.shape(0)));
  copy_into_rays(from, &Ray::origin_m, rays);
  copy_into_rays(toward, &Ray::direction, rays);
  // NaN or Inf would make castRay's walk meaningless (its key check refuses NaN only).
  for (std::size_t i = 0; i < rays.size(); ++i) {
    if (!rays[i].origin_m.allFinite()) throw py::value_error("origins: row " + std::to_string(i) + " is not finite");
    if (!rays[i].direction.allFinite()) throw py::value_error("directions: row " + std::to_string(i) + " is not finite");
  }
  return rays;
}

std::vector<Eigen::Vector3f> to_points_f(const py::handle& points, const char* what) {
  const py::array array = checked_points(points, what);
  if (py::isinstance<py::array_t<double>>(array)) return copy_points<Eigen::Vector3f, double>(array);
  if (array.flags() & py::array::c_style) {  // the common case: one copy of packed floats
    static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float));
    std::vector<Eigen::Vector3f> copy(static_cast<std::size_t>(array.shape(0)));
    if (!copy.empty()) std::memcpy(static_cast<void*>(copy.data()), array.data(), copy.size() * sizeof(Eigen::Vector3f));
    return copy;
  }
  return copy_points<Eigen::Vector3f, float>(array);
}

std::vector<Eigen::Vector3d> to_points_d(const py::handle& points, const char* what) {
  const py::array array = checked_points(points, what);
  if (py::isinstance<py::array_t<double>>(array)) return copy_points<Eigen::Vector3d, double>(array);
  return copy_points<Eigen::Vector3d, float>(array);
}

Eigen::Vector3f to_vector3f(const py::handle& vector, const char* what) {
  py::array array = py::array::ensure(vector);
  if (!array || !(array.dtype().kind() == 'f' || array.dtype().kind() == 'i' || array.dtype().kind() == 'u'))
    throw py::type_error(std::string(what) + ": expected 3 numbers");
  if (array.size() != 3 || array.ndim() != 1)
    throw py::value_error(std::string(what) + ": expected 3 numbers, got shape " + shape_text(array));
  const auto values = py::array_t<double, py::array::forcecast>::ensure(array).unchecked<1>();
  for (int axis = 0; axis < 3; ++axis)
    if (!std::isfinite(values(axis)))
      throw py::value_error(std::string(what) + ": must be finite, got " + std::to_string(values(axis)));
  return Eigen::Vector3f(static_cast<float>(values(0)), static_cast<float>(values(1)), static_cast<float>(values(2)));
}

py::array_t<float> points_to_array(std::vector<Eigen::Vector3f>&& points) {
  auto* owned = new std::vector<Eigen::Vector3f>(std::move(points));
  py::capsule free_when_done(owned, [](void* data) { delete static_cast<std::vector<Eigen::Vector3f>*>(data); });
  const auto n = static_cast<py::ssize_t>(owned->size());
  return py::array_t<float>({n, py::ssize_t{3}}, {py::ssize_t{3 * sizeof(float)}, py::ssize_t{sizeof(float)}},
                            owned->empty() ? nullptr : owned->front().data(), free_when_done);
}

}  // namespace octoray::python
