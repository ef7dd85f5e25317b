// SPDX-License-Identifier: BSD-3-Clause
#include "progress.hpp"

#include <algorithm>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace octoray::cli {

namespace {
constexpr int kBarWidth = 30;
constexpr auto kRedrawInterval = std::chrono::milliseconds(100);

std::string format_duration(double seconds) {
  const long total = static_cast<long>(seconds + 0.5);
  char text[32];
  std::snprintf(text, sizeof(text), "%ld:%02ld:%02ld", total / 3600, (total / 60) % 60, total % 60);
  return text;
}
}  // namespace

ProgressBar::ProgressBar()
    : enabled_(::isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(double fraction_done, uint64_t points) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && now - last_draw_ < kRedrawInterval && fraction_done < 1.0) return;
  last_draw_ = now;
  drawn_ = true;

  const double fraction = std::clamp(fraction_done, 0.0, 1.0);
  const double elapsed_s = std::chrono::duration<double>(now - start_).count();
  const int filled = static_cast<int>(fraction * kBarWidth);
  const std::string bar = std::string(filled, '#') + std::string(kBarWidth - filled, '.');
  const double rate_mpts = elapsed_s > 0.0 ? points / elapsed_s / 1e6 : 0.0;
  // The ETA assumes the rest goes at the average rate so far.
  const std::string eta = fraction > 0.0 ? format_duration(elapsed_s * (1.0 - fraction) / fraction) : "?";
  std::fprintf(stderr, "\r[%s] %3.0f%%  %.2f M points/s  ETA %s\033[K", bar.c_str(), fraction * 100.0, rate_mpts,
               eta.c_str());
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (!drawn_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace octoray::cli
