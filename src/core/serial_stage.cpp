// SPDX-License-Identifier: BSD-3-Clause
#include "core/key_collector.hpp"
#include "core/update_stage.hpp"

namespace octoray::detail {

namespace {

class SerialStage final : public UpdateStage {
 public:
  explicit SerialStage(const TraversalParams& params) : params_(params) {}

  void compute(const Scan& scan, ScanUpdates& out) override {
    out.clear();
    collector_.clear();
    if (!is_finite(scan.origin_world)) {
      out.non_finite_points = scan.points_world.size();
      return;
    }
    for (const Eigen::Vector3f& point : scan.points_world) {
      if (!is_finite(point)) {
        ++out.non_finite_points;
        continue;
      }
      ++out.rays;
      const RayResult result = trace_point(
          scan.origin_world, point, params_,
          [&](const Key& key) {
            collector_.add_free(key);
            ++out.ray_steps;
          },
          [&](const Key& key) { collector_.add_occupied(key); });
      if (result == RayResult::dropped) ++out.dropped_rays;
    }
    collector_.extract_sorted(out.updates);
  }

 private:
  TraversalParams params_;
  KeyCollector collector_;
};

}  // namespace

std::unique_ptr<UpdateStage> make_serial_stage(const TraversalParams& params) {
  return std::make_unique<SerialStage>(params);
}

}  // namespace octoray::detail
