// SPDX-License-Identifier: BSD-3-Clause
// octomath's Pose6D::transform, inlined: graph2tree poses every point through it, and the
// out-of-line quaternion products of liboctomath cost more than reading the point. The same
// float operations in the same order (the library builds with -ffp-contract=off), so the
// result equals octomath's bit for bit, including the products with the zero scalar part,
// which decide signed zeros and NaNs; tests/readers_test.cpp checks it against liboctomath.
#pragma once

#include <octomap/math/Pose6D.h>

#include <Eigen/Core>
#include <span>

namespace octoray::detail {

class OctomathPose {
 public:
  explicit OctomathPose(const octomath::Pose6D& pose)
      : rotation_{pose.rot().u(), pose.rot().x(), pose.rot().y(), pose.rot().z()},
        inverse_{rotation_.u, -rotation_.x, -rotation_.y, -rotation_.z},
        translation_{pose.trans().x(), pose.trans().y(), pose.trans().z()} {}

  /// rot().rotate(p) + trans(), as Pose6D::transform computes it.
  Eigen::Vector3f transform(const Eigen::Vector3f& p) const {
    const Quaternion rotated = multiply(multiply(rotation_, Quaternion{0.0f, p.x(), p.y(), p.z()}), inverse_);
    return {rotated.x + translation_.x(), rotated.y + translation_.y(), rotated.z + translation_.z()};
  }

  /// transform() of every point, in place: eight points at a time in AVX registers where
  /// the CPU has AVX2, each lane with transform()'s float operations in its order.
  void transform_all(std::span<Eigen::Vector3f> points) const;

 private:
  void transform_eights(Eigen::Vector3f* points, std::size_t count) const;

  struct Quaternion {
    float u, x, y, z;
  };

  // Quaternion::operator*, term for term.
  static Quaternion multiply(const Quaternion& a, const Quaternion& b) {
    return {a.u * b.u - a.x * b.x - a.y * b.y - a.z * b.z, a.y * b.z - b.y * a.z + a.u * b.x + b.u * a.x,
            a.z * b.x - b.z * a.x + a.u * b.y + b.u * a.y, a.x * b.y - b.x * a.y + a.u * b.z + b.u * a.z};
  }

  Quaternion rotation_;
  Quaternion inverse_;
  Eigen::Vector3f translation_;
};

}  // namespace octoray::detail
