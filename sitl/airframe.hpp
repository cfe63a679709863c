// The simulated airframe: what the vehicle really is, written here and nowhere else in the
// plant. The firmware has its own belief of it (control::VehicleParams); by default both are
// the paper's Table 1, and a scenario may fly a plant that differs from the belief
// (windhover-sim --plant-mass-scale and friends), as a real vehicle does from its datasheet.
#pragma once

namespace windhover::sitl {

inline constexpr double kGravity_mps2 = 9.81;  ///< g of (15)/(39)

/// The motors' electronic speed controllers: a DroneCAN RawCommand value c in int14 means
/// c / kEscFullScale of the full-scale speed (c = 8191: full speed forward).
struct EscParams {
  static constexpr double kEscFullScale = 8191.0;
  double full_scale_radps = 1000.0;  ///< rotor speed at command +8191
  bool reversible = true;            ///< 3D ESCs; forward-only ones clamp reverse commands to 0
};

struct Airframe {
  double mass_kg = 0.52;                ///< m, without payload
  double arm_m = 0.232;                 ///< l
  double thrust_coeff_Ns2 = 3.13e-5;    ///< b: rotor thrust b Omega^2 [N]
  double drag_coeff_Nms2 = 7.5e-7;      ///< d: rotor drag torque d Omega^2 [N m]
  double ixx_kgm2 = 6.228e-3;
  double iyy_kgm2 = 6.225e-3;
  double izz_kgm2 = 1.121e-2;
  EscParams esc{};
};

/// Factors on the paper's airframe (1 = the paper): what windhover-sim --plant-*-scale set.
struct AirframeScale {
  double mass = 1.0;
  double inertia = 1.0;  ///< all three moments
  double thrust = 1.0;   ///< b
  double drag = 1.0;     ///< d
  double arm = 1.0;      ///< l
};

inline Airframe scaled(Airframe a, const AirframeScale& s) noexcept {
  a.mass_kg *= s.mass;
  a.ixx_kgm2 *= s.inertia;
  a.iyy_kgm2 *= s.inertia;
  a.izz_kgm2 *= s.inertia;
  a.thrust_coeff_Ns2 *= s.thrust;
  a.drag_coeff_Nms2 *= s.drag;
  a.arm_m *= s.arm;
  return a;
}

}  // namespace windhover::sitl
