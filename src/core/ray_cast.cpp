// SPDX-License-Identifier: BSD-3-Clause
// OcTree::castRay step for step (its own DDA, which differs from computeRayKeys in the
// half-voxel offset), with each voxel looked up from the deepest node it shares with the
// previous voxel instead of from the root; and batches of rays in parallel.
#include "core/octree_storage.hpp"
#include "core/ray_keys.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <bit>
#include <cmath>
#include <limits>

namespace octoray {

namespace {

using detail::OctreeStorage;

/// Answers OcTree::search(key) for a walk of neighbouring keys: the nodes above the
/// depth where the new key's bits first differ are those of the previous key.
class PathSearch {
 public:
  explicit PathSearch(const OctreeStorage& impl) : impl_(impl) {}

  /// The log-odds of the node search(key) finds, or nothing in unknown space.
  std::optional<float> find(const Key& key) {
    if (!impl_.has_root) return std::nullopt;
    int depth = 0;
    if (reached_ < 0) {
      path_[0] = NodeRef{detail::kRootArena, 0};
    } else {
      const auto differing = static_cast<uint16_t>((key.x ^ key_.x) | (key.y ^ key_.y) | (key.z ^ key_.z));
      depth = std::min(std::countl_zero(differing), reached_);  // leading equal bits = shared depth
    }
    key_ = key;
    for (; depth < kTreeDepth; ++depth) {
      const NodeRef ref = path_[depth];
      const detail::Node& node = impl_.node(ref);
      if (node.children == detail::kNoChildren) {  // a leaf (pruned or not) covers the key
        reached_ = depth;
        return node.log_odds;
      }
      const uint32_t arena = OctreeStorage::child_arena(ref);
      const int pos = detail::child_index_at(key, depth);
      if (!((impl_.arenas[arena].masks[node.children] >> pos) & 1)) {
        reached_ = depth;
        return std::nullopt;
      }
      path_[depth + 1] = NodeRef{arena, node.children * 8 + static_cast<uint32_t>(pos)};
    }
    reached_ = kTreeDepth;
    return impl_.node(path_[kTreeDepth]).log_odds;
  }

 private:
  const OctreeStorage& impl_;
  std::array<NodeRef, kTreeDepth + 1> path_;
  int reached_ = -1;  ///< depth of the last node found (path_ valid down to it); -1: none
  Key key_;
};

}  // namespace

RayHit Octree::cast_ray(const Eigen::Vector3f& origin_m, const Eigen::Vector3f& direction_in, bool ignore_unknown,
                        double max_range_m) const {
  RayHit result;
  const auto origin_key = detail::point_to_key(origin_m, 1.0 / resolution_m_);
  if (!origin_key) return result;
  const auto finish = [&](const uint16_t key[3], bool hit) {
    result.hit = hit;
    result.has_end = true;
    result.end_key = Key{key[0], key[1], key[2]};
    for (int axis = 0; axis < 3; ++axis)
      result.end_m[axis] = static_cast<float>(octoray::key_to_coord(key[axis], resolution_m_));
    return result;
  };

  uint16_t current[3] = {origin_key->x, origin_key->y, origin_key->z};
  PathSearch search(*impl_);
  if (const auto start = search.find(*origin_key)) {
    if (is_occupied(*start)) return finish(current, true);
  } else if (!ignore_unknown) {
    return finish(current, false);
  }

  Eigen::Vector3f direction = direction_in;  // Vector3::normalized()
  const double length = detail::octomap_norm(direction_in);
  if (length > 0)
    for (int axis = 0; axis < 3; ++axis) direction[axis] /= static_cast<float>(length);

  int step[3];
  double t_max[3];
  double t_delta[3];
  for (int i = 0; i < 3; ++i) {
    step[i] = direction[i] > 0.0f ? 1 : (direction[i] < 0.0f ? -1 : 0);
    if (step[i] != 0) {
      // castRay adds the half voxel in double (computeRayKeys rounds it to float first).
      const double voxel_border = octoray::key_to_coord(current[i], resolution_m_) + double(step[i] * resolution_m_ * 0.5);
      t_max[i] = (voxel_border - origin_m[i]) / direction[i];
      t_delta[i] = resolution_m_ / std::fabs(direction[i]);
    } else {
      t_max[i] = std::numeric_limits<double>::max();
      t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  if (step[0] == 0 && step[1] == 0 && step[2] == 0) return result;  // OctoMap: no end

  const bool max_range_set = max_range_m > 0.0;
  const double max_range_sq = max_range_m * max_range_m;
  float centre[3];  // castRay's `end`: the float centre of the current voxel
  for (int axis = 0; axis < 3; ++axis) centre[axis] = static_cast<float>(octoray::key_to_coord(current[axis], resolution_m_));
  while (true) {
    int dim;
    if (t_max[0] < t_max[1]) {
      dim = t_max[0] < t_max[2] ? 0 : 2;
    } else {
      dim = t_max[1] < t_max[2] ? 1 : 2;
    }
    if ((step[dim] < 0 && current[dim] == 0) || (step[dim] > 0 && current[dim] == 2 * kTreeMaxVal - 1))
      return finish(current, false);  // the edge of the key range
    current[dim] = static_cast<uint16_t>(current[dim] + step[dim]);
    t_max[dim] += t_delta[dim];
    centre[dim] = static_cast<float>(octoray::key_to_coord(current[dim], resolution_m_));

    if (max_range_set) {
      // float differences and squares summed in double, as castRay on point3d.
      double distance_sq = 0.0;
      for (int j = 0; j < 3; ++j) {
        const float d = centre[j] - origin_m[j];
        distance_sq += d * d;
      }
      if (distance_sq > max_range_sq) return finish(current, false);
    }
    const auto node = search.find(Key{current[0], current[1], current[2]});
    if (node) {
      if (is_occupied(*node)) return finish(current, true);
    } else if (!ignore_unknown) {
      return finish(current, false);
    }
  }
}

struct RayCaster::Impl {
  explicit Impl(int thread_count)
      : threads(thread_count > 0 ? thread_count : tbb::this_task_arena::max_concurrency()), arena(threads) {}
  int threads;
  tbb::task_arena arena;
};

RayCaster::RayCaster(int threads) : impl_(std::make_unique<Impl>(threads)) {}
RayCaster::~RayCaster() = default;
RayCaster::RayCaster(RayCaster&&) noexcept = default;
RayCaster& RayCaster::operator=(RayCaster&&) noexcept = default;
int RayCaster::threads() const { return impl_->threads; }

void RayCaster::cast(const Octree& tree, std::span<const Ray> rays, bool ignore_unknown, double max_range_m,
                     std::vector<RayHit>& hits) {
  hits.resize(rays.size());
  impl_->arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 256), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i)
        hits[i] = tree.cast_ray(rays[i].origin_m, rays[i].direction, ignore_unknown, max_range_m);
    });
  });
}

std::vector<RayHit> Octree::cast_rays(std::span<const Ray> rays, bool ignore_unknown, double max_range_m,
                                      int threads) const {
  std::vector<RayHit> hits;
  RayCaster(threads).cast(*this, rays, ignore_unknown, max_range_m, hits);
  return hits;
}

}  // namespace octoray
