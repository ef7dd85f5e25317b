// SPDX-License-Identifier: BSD-3-Clause
// Posing a scan, eight points a step: the quaternion products of octomath_pose.hpp on eight
// points' coordinates at once. Each multiplication, addition and subtraction is the scalar
// one's, lane by lane, in the same order (AVX2 without FMA: nothing is fused), so every
// point equals transform()'s bit for bit, signed zeros and NaNs included.
#include "io/octomath_pose.hpp"

#include <immintrin.h>

namespace octoray::detail {

void OctomathPose::transform_all(std::span<Eigen::Vector3f> points) const {
  static const bool has_avx2 = __builtin_cpu_supports("avx2");
  std::size_t done = 0;
  if (has_avx2) {
    done = points.size() / 8 * 8;
    transform_eights(points.data(), done);
  }
  for (std::size_t i = done; i < points.size(); ++i) points[i] = transform(points[i]);
}

[[gnu::target("avx2")]] void OctomathPose::transform_eights(Eigen::Vector3f* points, std::size_t count) const {
  const __m256 ru = _mm256_set1_ps(rotation_.u), rx = _mm256_set1_ps(rotation_.x);
  const __m256 ry = _mm256_set1_ps(rotation_.y), rz = _mm256_set1_ps(rotation_.z);
  const __m256 iu = _mm256_set1_ps(inverse_.u), ix = _mm256_set1_ps(inverse_.x);
  const __m256 iy = _mm256_set1_ps(inverse_.y), iz = _mm256_set1_ps(inverse_.z);
  const __m256 tx = _mm256_set1_ps(translation_.x()), ty = _mm256_set1_ps(translation_.y());
  const __m256 tz = _mm256_set1_ps(translation_.z());
  const __m256 zero = _mm256_setzero_ps();
  const auto mul = _mm256_mul_ps;
  const auto add = _mm256_add_ps;
  const auto sub = _mm256_sub_ps;
  for (std::size_t first = 0; first < count; first += 8) {
    alignas(32) float x[8], y[8], z[8];
    for (int k = 0; k < 8; ++k) x[k] = points[first + k].x(), y[k] = points[first + k].y(), z[k] = points[first + k].z();
    const __m256 px = _mm256_load_ps(x), py = _mm256_load_ps(y), pz = _mm256_load_ps(z);
    // a = rotation, b = (0, p): multiply()'s terms; its scalar part u is kept for the second.
    const __m256 au = sub(sub(sub(mul(ru, zero), mul(rx, px)), mul(ry, py)), mul(rz, pz));
    const __m256 ax = add(add(sub(mul(ry, pz), mul(py, rz)), mul(ru, px)), mul(zero, rx));
    const __m256 ay = add(add(sub(mul(rz, px), mul(pz, rx)), mul(ru, py)), mul(zero, ry));
    const __m256 az = add(add(sub(mul(rx, py), mul(px, ry)), mul(ru, pz)), mul(zero, rz));
    // (a * inverse): its vector part; the scalar part is not used.
    const __m256 qx = add(add(sub(mul(ay, iz), mul(iy, az)), mul(au, ix)), mul(iu, ax));
    const __m256 qy = add(add(sub(mul(az, ix), mul(iz, ax)), mul(au, iy)), mul(iu, ay));
    const __m256 qz = add(add(sub(mul(ax, iy), mul(ix, ay)), mul(au, iz)), mul(iu, az));
    _mm256_store_ps(x, add(qx, tx));
    _mm256_store_ps(y, add(qy, ty));
    _mm256_store_ps(z, add(qz, tz));
    for (int k = 0; k < 8; ++k) points[first + k] = Eigen::Vector3f(x[k], y[k], z[k]);
  }
}

}  // namespace octoray::detail
