// Small fixed-size 3-vector, 3x3 and quaternion arithmetic of the state estimator.
//
// Plain arrays of Real, no Eigen: the filter's matrices are sparse in known places
// (ekf_core.cpp writes them out), and 3-vectors are all it needs besides. Quaternions are
// [w, x, y, z], Hamilton product, and rotate body vectors into the world frame (z up):
// v_w = q (x) v_b (x) q*. Angles go through the firmware's own sin, cos, asin, acos
// (firmware/math/elementary.hpp), so host and image compute the same bits.
#pragma once

#include <array>
#include <cmath>

#include "firmware/math/elementary.hpp"
#include "firmware/math/guarded.hpp"
#include "firmware/math/real.hpp"

namespace windhover::nav {

using Vec3 = std::array<Real, 3>;
using Mat3 = std::array<Vec3, 3>;  ///< row-major: m[row][col]
using Quat = std::array<Real, 4>;  ///< [w, x, y, z]

inline constexpr Real kPi = Real(3.14159265358979323846);

constexpr Vec3 add(const Vec3& a, const Vec3& b) noexcept {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
constexpr Vec3 sub(const Vec3& a, const Vec3& b) noexcept {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
constexpr Vec3 scale(const Vec3& a, Real s) noexcept { return {a[0] * s, a[1] * s, a[2] * s}; }
constexpr Real dot(const Vec3& a, const Vec3& b) noexcept {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
constexpr Vec3 cross(const Vec3& a, const Vec3& b) noexcept {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline Real norm(const Vec3& a) noexcept { return std::sqrt(dot(a, a)); }

constexpr Vec3 mul(const Mat3& m, const Vec3& v) noexcept {
  return {dot(m[0], v), dot(m[1], v), dot(m[2], v)};
}
/// m^T v
constexpr Vec3 mul_transposed(const Mat3& m, const Vec3& v) noexcept {
  return {m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
          m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
          m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2]};
}
/// [a]x, the matrix with [a]x b = a x b.
constexpr Mat3 skew(const Vec3& a) noexcept {
  return {{{Real(0), -a[2], a[1]}, {a[2], Real(0), -a[0]}, {-a[1], a[0], Real(0)}}};
}

constexpr Quat multiply(const Quat& a, const Quat& b) noexcept {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
          a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}
constexpr Quat conjugate(const Quat& q) noexcept { return {q[0], -q[1], -q[2], -q[3]}; }

/// q / |q|, with w >= 0 (q and -q are the same rotation; one sign keeps errors small). A zero
/// or non-finite q gives the identity.
inline Quat normalized(const Quat& q) noexcept {
  const Real n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  if (!(n2 > Real(0)) || !math::detail::is_finite(n2)) return {Real(1), Real(0), Real(0), Real(0)};
  const Real s = (q[0] < Real(0) ? Real(-1) : Real(1)) / std::sqrt(n2);
  return {q[0] * s, q[1] * s, q[2] * s, q[3] * s};
}

/// The rotation by the rotation vector r [rad] (axis times angle) as a unit quaternion.
/// Below 0.01 rad (every IMU interval under 1 rad/s at 100 Hz, every correction) the series
///   cos(a/2) = 1 - a^2/8 + a^4/384,  sin(a/2)/a = 1/2 - a^2/48 + a^4/3840,
/// whose first neglected terms (a^6/46080) are below 1e-16: exact in double, and no sin, cos
/// or square root.
inline Quat quat_exp(const Vec3& r_rad) noexcept {
  const Real a2 = dot(r_rad, r_rad);
  if (a2 < Real(1e-4)) {
    const Real a4 = a2 * a2;
    const Real k = Real(0.5) - a2 / Real(48) + a4 / Real(3840);
    return {Real(1) - a2 / Real(8) + a4 / Real(384), r_rad[0] * k, r_rad[1] * k, r_rad[2] * k};
  }
  const Real angle = std::sqrt(a2);
  const Real half = Real(0.5) * angle;
  const Real k = math::sin(half) / angle;
  return {math::cos(half), r_rad[0] * k, r_rad[1] * k, r_rad[2] * k};
}

/// The rotation vector [rad] of a unit quaternion (its angle in [0, pi]).
inline Vec3 quat_log(const Quat& q_in) noexcept {
  const Quat q = normalized(q_in);
  const Vec3 v{q[1], q[2], q[3]};
  const Real s = norm(v);
  if (s < Real(1e-9)) return scale(v, Real(2));
  // angle = 2 atan2(s, w); with w >= 0 and s <= 1, asin is well conditioned for s < 0.7 and
  // acos(w) for the rest.
  const Real half = s < Real(0.7) ? math::safe_asin(s).value : math::safe_acos(q[0]).value;
  return scale(v, Real(2) * half / s);
}

/// The rotation matrix of q (body to world).
constexpr Mat3 rotation(const Quat& q) noexcept {
  const Real w = q[0], x = q[1], y = q[2], z = q[3];
  return {{{Real(1) - Real(2) * (y * y + z * z), Real(2) * (x * y - w * z), Real(2) * (x * z + w * y)},
           {Real(2) * (x * y + w * z), Real(1) - Real(2) * (x * x + z * z), Real(2) * (y * z - w * x)},
           {Real(2) * (x * z - w * y), Real(2) * (y * z + w * x), Real(1) - Real(2) * (x * x + y * y)}}};
}

/// atan2(y, x) [rad] in (-pi, pi] from the firmware's asin and acos: each is used where its
/// argument stays within [-0.71, 0.71], so neither meets the ill-conditioned end of its range.
inline Real atan2(Real y, Real x) noexcept {
  const Real r = std::sqrt(x * x + y * y);
  if (!(r > Real(0))) return Real(0);
  const Real ay = y < Real(0) ? -y : y;
  const Real ax = x < Real(0) ? -x : x;
  if (ay <= ax) {
    const Real a = math::safe_asin(y / r).value;  // in [-pi/4, pi/4]
    if (x >= Real(0)) return a;
    return y >= Real(0) ? kPi - a : -kPi - a;
  }
  const Real a = math::safe_acos(x / r).value;  // in [pi/4, 3pi/4]
  return y >= Real(0) ? a : -a;
}

/// Roll, pitch, yaw [rad] of q in the Z-Y-X (yaw, then pitch, then roll) convention of
/// right-handed rotations: R = Rz(yaw) Ry(pitch) Rx(roll). Pitch is clamped at +-pi/2.
inline Vec3 euler_zyx(const Quat& q) noexcept {
  const Real w = q[0], x = q[1], y = q[2], z = q[3];
  const Real roll = atan2(Real(2) * (w * x + y * z), Real(1) - Real(2) * (x * x + y * y));
  const Real pitch = math::safe_asin(Real(2) * (w * y - z * x)).value;
  const Real yaw = atan2(Real(2) * (w * z + x * y), Real(1) - Real(2) * (y * y + z * z));
  return {roll, pitch, yaw};
}

/// The quaternion of Z-Y-X Euler angles [rad] (the inverse of euler_zyx).
inline Quat quat_from_euler_zyx(Real roll_rad, Real pitch_rad, Real yaw_rad) noexcept {
  const Real cr = math::cos(Real(0.5) * roll_rad), sr = math::sin(Real(0.5) * roll_rad);
  const Real cp = math::cos(Real(0.5) * pitch_rad), sp = math::sin(Real(0.5) * pitch_rad);
  const Real cy = math::cos(Real(0.5) * yaw_rad), sy = math::sin(Real(0.5) * yaw_rad);
  return normalized({cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                     cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy});
}

}  // namespace windhover::nav
