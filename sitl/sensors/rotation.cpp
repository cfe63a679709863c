#include "sitl/sensors/rotation.hpp"

#include <cmath>

namespace windhover::sitl {

Mat3 mul(const Mat3& a, const Mat3& b) noexcept {
  Mat3 c{};
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
  }
  return c;
}

Vec3 mul(const Mat3& a, const Vec3& v) noexcept {
  return {a[0][0] * v[0] + a[0][1] * v[1] + a[0][2] * v[2], a[1][0] * v[0] + a[1][1] * v[1] + a[1][2] * v[2],
          a[2][0] * v[0] + a[2][1] * v[1] + a[2][2] * v[2]};
}

Mat3 transpose(const Mat3& a) noexcept {
  return {{{a[0][0], a[1][0], a[2][0]}, {a[0][1], a[1][1], a[2][1]}, {a[0][2], a[1][2], a[2][2]}}};
}

Mat3 identity3() noexcept { return {{{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}}}; }

namespace {
Mat3 rx(double a) noexcept {
  const double c = std::cos(a), s = std::sin(a);
  return {{{1.0, 0.0, 0.0}, {0.0, c, -s}, {0.0, s, c}}};
}
Mat3 ry(double a) noexcept {
  const double c = std::cos(a), s = std::sin(a);
  return {{{c, 0.0, s}, {0.0, 1.0, 0.0}, {-s, 0.0, c}}};
}
Mat3 rz(double a) noexcept {
  const double c = std::cos(a), s = std::sin(a);
  return {{{c, -s, 0.0}, {s, c, 0.0}, {0.0, 0.0, 1.0}}};
}
}  // namespace

Mat3 attitude_dcm(const Vec3& att) noexcept {
  // Rz(pi) exactly: diag(-1, -1, 1), not cos(pi) rounded.
  Mat3 r = mul(mul(ry(att[1]), rx(att[0])), rz(att[2]));
  for (std::size_t j = 0; j < 3; ++j) {
    r[0][j] = -r[0][j];
    r[1][j] = -r[1][j];
  }
  return r;
}

Mat3 exp_so3(const Vec3& v) noexcept {
  const double a2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  const double a = std::sqrt(a2);
  // sin(a)/a and (1 - cos(a))/a^2 by their series below 1e-4 rad (error < 1e-17).
  const double s = a < 1e-4 ? 1.0 - a2 / 6.0 : std::sin(a) / a;
  const double c = a < 1e-4 ? 0.5 - a2 / 24.0 : (1.0 - std::cos(a)) / a2;
  const Mat3 k = {{{0.0, -v[2], v[1]}, {v[2], 0.0, -v[0]}, {-v[1], v[0], 0.0}}};
  const Mat3 k2 = mul(k, k);
  Mat3 r = identity3();
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) r[i][j] += s * k[i][j] + c * k2[i][j];
  }
  return r;
}

Vec3 log_so3(const Mat3& r) noexcept {
  const double tr = r[0][0] + r[1][1] + r[2][2];
  const Vec3 w = {0.5 * (r[2][1] - r[1][2]), 0.5 * (r[0][2] - r[2][0]), 0.5 * (r[1][0] - r[0][1])};
  const double sin_a = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  const double cos_a = 0.5 * (tr - 1.0);
  const double a = std::atan2(sin_a, cos_a);
  if (cos_a > -0.99) {
    // a / sin(a) by its series for small angles.
    const double f = sin_a < 1e-6 ? 1.0 + a * a / 6.0 : a / sin_a;
    return {f * w[0], f * w[1], f * w[2]};
  }
  // Near pi: the axis from the symmetric part, R + R^T = 2 cos(a) I + 2 (1 - cos(a)) u u^T.
  std::size_t k = 0;
  for (std::size_t i = 1; i < 3; ++i) {
    if (r[i][i] > r[k][k]) k = i;
  }
  Vec3 u{};
  const double d = 1.0 - cos_a;
  u[k] = std::sqrt((r[k][k] - cos_a) / d);
  for (std::size_t i = 0; i < 3; ++i) {
    if (i != k) u[i] = (r[i][k] + r[k][i]) / (2.0 * d * u[k]);
  }
  // The sign of the axis from the antisymmetric part.
  const double dot = u[0] * w[0] + u[1] * w[1] + u[2] * w[2];
  const double sgn = dot < 0.0 ? -1.0 : 1.0;
  return {sgn * a * u[0], sgn * a * u[1], sgn * a * u[2]};
}

Quat quat_of_dcm(const Mat3& r) noexcept {
  const Vec3 v = log_so3(r);
  const double a = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  const double s = a < 1e-8 ? 0.5 : std::sin(0.5 * a) / a;
  return {std::cos(0.5 * a), s * v[0], s * v[1], s * v[2]};
}

Mat3 dcm_of_quat(const Quat& q) noexcept {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {{{1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)},
           {2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)},
           {2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)}}};
}

}  // namespace windhover::sitl
