// SPDX-License-Identifier: BSD-3-Clause
// The checks behind every validate(): each throws InvalidConfig naming the field, the rule
// and the value, in one short line ("max_range_m must be a finite number (got nan)").
#pragma once

#include <octoray/config.hpp>

#include <cmath>
#include <sstream>
#include <string>

namespace octoray::detail {

/// A value as a person reads it: shortest form, "nan", "inf".
inline std::string number_text(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

inline void check_finite(const char* field, double value) {
  if (!std::isfinite(value))
    throw InvalidConfig(field, std::string(field) + " must be a finite number (got " + number_text(value) + ")");
}

/// Finite and > 0.
inline void check_positive(const char* field, double value) {
  check_finite(field, value);
  if (!(value > 0.0)) throw InvalidConfig(field, std::string(field) + " must be positive (got " + number_text(value) + ")");
}

/// Finite and >= 0.
inline void check_not_negative(const char* field, double value) {
  check_finite(field, value);
  if (!(value >= 0.0))
    throw InvalidConfig(field, std::string(field) + " must not be negative (got " + number_text(value) + ")");
}

/// low <= value <= high (finite).
inline void check_within(const char* field, double value, double low, double high) {
  check_finite(field, value);
  if (!(value >= low && value <= high))
    throw InvalidConfig(field, std::string(field) + " must lie in [" + number_text(low) + ", " + number_text(high) +
                                   "] (got " + number_text(value) + ")");
}

}  // namespace octoray::detail
