// SPDX-License-Identifier: BSD-3-Clause
// numpy arrays in and out: every check that refuses a bad argument runs before a binding
// touches a map, so a refused call leaves it unchanged.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <octoray/ray_cast.hpp>

#include <Eigen/Core>
#include <vector>

namespace octoray::python {

namespace py = pybind11;

/// @brief An (N, 3) float32 array as points, float64 rounded to float; any strides.
/// @throws TypeError for another dtype, ValueError for another shape (naming `what`).
std::vector<Eigen::Vector3f> to_points_f(const py::handle& points, const char* what);
/// @brief An (N, 3) float32 or float64 array as double points; any strides.
std::vector<Eigen::Vector3d> to_points_d(const py::handle& points, const char* what);
/// @brief Rays from two (N, 3) float32 or float64 arrays (any strides), float64 rounded
/// to float. @throws as to_points_f; ValueError for row counts that differ or a NaN or
/// Inf coordinate (naming the row).
std::vector<Ray> to_rays(const py::handle& origins, const py::handle& directions);
/// @brief Three finite numbers (a sequence or a (3,) array) as a float vector.
/// @throws ValueError for NaN, Inf or another length; TypeError for non-numbers.
Eigen::Vector3f to_vector3f(const py::handle& vector, const char* what);

/// @brief A new C-contiguous array of `shape` (owned by numpy).
template <typename T>
py::array_t<T> new_array(std::vector<py::ssize_t> shape) {
  return py::array_t<T>(std::move(shape));
}

/// @brief Hands a vector's storage to numpy without copying: an (N, 3) float32 array.
py::array_t<float> points_to_array(std::vector<Eigen::Vector3f>&& points);

}  // namespace octoray::python
