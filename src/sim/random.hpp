// SPDX-License-Identifier: BSD-3-Clause
// Random numbers that are the same on every standard library: std::mt19937_64's output
// is fixed by the standard, but std::normal_distribution's algorithm is not.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace octoray::detail {

/// A double in (0, 1]: the top 53 bits of one draw, shifted off zero so log() is finite.
inline double uniform_open_closed(std::mt19937_64& rng) {
  return (static_cast<double>(rng() >> 11) + 1.0) * 0x1.0p-53;
}

/// A standard normal value by Box-Muller, always two draws (the second value is dropped),
/// so the stream advances the same whatever the value is used for.
inline double standard_normal(std::mt19937_64& rng) {
  const double u1 = uniform_open_closed(rng);
  const double u2 = uniform_open_closed(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace octoray::detail
