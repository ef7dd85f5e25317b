// SPDX-License-Identifier: BSD-3-Clause
// Random streams of the particle filter, one per (seed, purpose, step, particle), so that a
// particle's draws never depend on which thread moved which other particle, or in what order.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <numbers>

namespace octoray::detail {

/// What a stream is drawn for; part of its seed so two purposes never share draws.
enum class RandomPurpose : std::uint64_t { initial_cloud = 1, motion = 2, resampling = 3, odometry_perturbation = 4 };

/// SplitMix64 (Steele, Lea, Flood 2014): a 64-bit state that any key sets in O(1), unlike
/// mt19937_64's 312 words, and whose output is fixed by its definition on every platform.
class ParticleRandom {
 public:
  ParticleRandom(std::uint64_t seed, RandomPurpose purpose, std::uint64_t step, std::uint64_t particle) {
    state_ = mix(seed);
    state_ = mix(state_ ^ static_cast<std::uint64_t>(purpose));
    state_ = mix(state_ ^ step);
    state_ = mix(state_ ^ particle);
  }

  std::uint64_t next() {
    state_ += kGolden;
    return mix(state_);
  }
  /// A double in (0, 1].
  double uniform() { return (static_cast<double>(next() >> 11) + 1.0) * 0x1.0p-53; }
  /// A standard normal value by Box-Muller (two draws, the second value dropped).
  double normal() {
    const double u1 = uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  static constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;
  static std::uint64_t mix(std::uint64_t z) {
    z += kGolden;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::uint64_t state_ = 0;
};

/// Three standard normal values, drawn x first.
Eigen::Vector3d normal3(ParticleRandom& random);

}  // namespace octoray::detail
