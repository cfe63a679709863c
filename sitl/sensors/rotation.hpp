// Rotations for the sensor models: the plant's attitude (phi, theta, psi) as a direction-cosine
// matrix, and the exponential and logarithm of SO(3) that turn body rates into rotations.
//
// The body frame. The translational dynamics (37)-(39) put the thrust along
// (-sin(theta) cos(phi), sin(phi), cos(theta) cos(phi)) whatever psi is. The one rotation that
// does so, and whose body rates are (phidot, thetadot, psidot) at small angles (the rates the
// firmware's attitude loop already treats as p, q, r), is
//
//     R = Rz(pi) Ry(theta) Rx(phi) Rz(psi)        (body -> world, world Z up)
//
// so at zero attitude the body axes are (-X, -Y, Z) of the world: the paper's positive roll and
// pitch tilt the thrust towards +Y and -X. docs/model.md, "Sensors", writes it out.
#pragma once

#include <array>

#include "sitl/rigid_body.hpp"

namespace windhover::sitl {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<Vec3, 3>;  ///< row-major
using Quat = std::array<double, 4>;  ///< w, x, y, z; unit

Mat3 mul(const Mat3& a, const Mat3& b) noexcept;
Vec3 mul(const Mat3& a, const Vec3& v) noexcept;
Mat3 transpose(const Mat3& a) noexcept;
Mat3 identity3() noexcept;

/// R(phi, theta, psi) of the plant's attitude (body -> world).
Mat3 attitude_dcm(const Vec3& att_rad) noexcept;
/// Rotation by the vector v (axis v / |v|, angle |v|): Rodrigues' formula.
Mat3 exp_so3(const Vec3& v_rad) noexcept;
/// The rotation vector of R (angle in [0, pi]).
Vec3 log_so3(const Mat3& r) noexcept;
Quat quat_of_dcm(const Mat3& r) noexcept;
Mat3 dcm_of_quat(const Quat& q) noexcept;

}  // namespace windhover::sitl
