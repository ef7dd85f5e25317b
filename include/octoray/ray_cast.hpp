// SPDX-License-Identifier: BSD-3-Clause
// Ray casting results and a reusable parallel caster (Octree::cast_ray is the single ray).
#pragma once

#include <octoray/backend.hpp>
#include <octoray/key.hpp>

#include <Eigen/Core>
#include <memory>
#include <span>
#include <vector>

namespace octoray {

class Octree;

/// @brief A ray to cast: float coordinates, as octomap::point3d.
struct Ray {
  Eigen::Vector3f origin_m = Eigen::Vector3f::Zero();
  Eigen::Vector3f direction = Eigen::Vector3f::UnitX();  ///< any length; normalized as OctoMap does
};

/// @brief What OcTree::castRay(origin, direction, end, ignore_unknown, max_range) answers.
struct RayHit {
  bool hit = false;      ///< castRay's return value: an occupied voxel was reached
  bool has_end = false;  ///< castRay wrote `end`; false when the origin is outside the key
                         ///< range or the direction is zero (or NaN)
  Key end_key;           ///< the voxel `end` is the centre of (when has_end)
  Eigen::Vector3f end_m = Eigen::Vector3f::Zero();  ///< `end`: float centre of end_key
};

/// @brief Where a RayCaster casts. Every backend gives the same answers, bit for bit.
struct RayCasterOptions {
  /// serial: one thread; tbb: `threads` threads; vulkan: a device (the tree's voxel
  /// classes are uploaded to it, once for a tree promised unchanged, else every batch; a
  /// tree whose nodes are spread too far apart for them is cast on `threads` threads);
  /// automatic: as resolve_backend() says.
  Backend backend = Backend::tbb;
  int threads = 0;        ///< tbb's threads; 0: all cores
  int device_index = -1;  ///< vulkan's device (see list_compute_devices()); -1: the best usable
};

/// @brief Casts batches of rays on its own TBB task arena of `threads` threads (0: all
/// cores), or on a Vulkan device. Reuse one for many batches; one batch at a time per caster.
class RayCaster {
 public:
  explicit RayCaster(int threads = 0);
  /// @throws InvalidConfig for threads < 0 or device_index < -1; std::runtime_error when
  /// the backend cannot run here (a build without Vulkan, no device, or a device that
  /// lacks what the shader needs, such as shaderFloat64), saying why.
  explicit RayCaster(const RayCasterOptions& options);
  ~RayCaster();
  RayCaster(RayCaster&&) noexcept;
  RayCaster& operator=(RayCaster&&) noexcept;

  /// @brief hits[i] = tree.cast_ray(rays[i], ignore_unknown, max_range_m), for every i, in
  /// input order. The tree must not be modified meanwhile.
  void cast(const Octree& tree, std::span<const Ray> rays, bool ignore_unknown, double max_range_m,
            std::vector<RayHit>& hits);
  /// @brief Promises that `tree` stays unchanged while this caster lives (a localizer's
  /// map): what a large batch builds to cast on (the tree's voxel classes, about as costly
  /// as a walk over its nodes) is then built at the first batch against it, of any size,
  /// and kept for the next. Casting against it after a change gives wrong answers.
  void assume_unchanged(const Octree& tree);
  int threads() const;
  /// @brief The backend casting (never `automatic`).
  Backend backend() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace octoray
