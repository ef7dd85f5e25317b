// SPDX-License-Identifier: BSD-3-Clause
#include "core/serial_stage.hpp"

#include "core/key_collector.hpp"
#include "core/trace_points.hpp"

namespace octoray::detail {

namespace {

class SerialStage final : public UpdateStage {
 public:
  explicit SerialStage(const TraversalParams& params) : params_(params) {}

  void compute(const Scan& scan, ScanUpdates& out) override {
    collector_.clear();
    if (!begin_scan(scan, out)) return;
    trace_points(scan.origin_world, scan.points_world, params_, collector_, out.counters);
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
