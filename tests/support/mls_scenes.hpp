// SPDX-License-Identifier: BSD-3-Clause
// Synthetic scenes with known surfaces for the MLS tests: points on planes, with
// deterministic noise, as scans from a sensor origin.
#pragma once

#include <octoray/mls.hpp>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

namespace octoray::test {

class SceneBuilder {
 public:
  explicit SceneBuilder(Eigen::Vector3f origin = Eigen::Vector3f(0.0f, 0.0f, 1.5f), float noise_m = 0.005f)
      : origin_(origin), noise_m_(noise_m) {}

  /// Points on z = height(x, y) over a rectangle, spaced `step_m`.
  void surface(float x0, float x1, float y0, float y1, const std::function<float(float, float)>& height,
               float step_m = 0.025f) {
    for (float x = x0 + step_m / 2; x < x1; x += step_m)
      for (float y = y0 + step_m / 2; y < y1; y += step_m) add(x, y, height(x, y));
  }
  void plane(float x0, float x1, float y0, float y1, float z, float step_m = 0.025f) {
    surface(x0, x1, y0, y1, [z](float, float) { return z; }, step_m);
  }
  /// A wall in the plane x = x_m, from y0 to y1, points from z0 to z1.
  void wall(float x_m, float y0, float y1, float z0, float z1, float step_m = 0.025f) {
    for (float y = y0 + step_m / 2; y < y1; y += step_m)
      for (float z = z0; z <= z1 + 1e-6f; z += step_m) add(x_m, y, z);
  }
  Scan scan() const { return Scan{origin_, points_}; }
  /// The scan's points as measurements, in an order shuffled with `seed`.
  std::vector<Measurement> shuffled(const MlsConfig& config, unsigned seed) const {
    std::vector<Measurement> m = to_measurements(scan(), config);
    std::shuffle(m.begin(), m.end(), std::mt19937(seed));
    return m;
  }

 private:
  void add(float x, float y, float z) {
    points_.emplace_back(x, y, z + noise_m_ * noise_(rng_));
  }
  Eigen::Vector3f origin_;
  float noise_m_;
  std::mt19937 rng_{7};
  std::uniform_real_distribution<float> noise_{-1.0f, 1.0f};
  std::vector<Eigen::Vector3f> points_;
};

/// A bridge: ground at z = 0 over [-5, 5]^2 and a deck over x in [-1, 1], underside at
/// 2.7 m seen from below and top at 3.0 m seen from above.
inline SceneBuilder bridge_scene() {
  SceneBuilder scene;
  scene.plane(-5, 5, -5, 5, 0.0f);
  scene.plane(-1, 1, -5, 5, 2.7f);
  scene.plane(-1, 1, -5, 5, 3.0f);
  return scene;
}

}  // namespace octoray::test
