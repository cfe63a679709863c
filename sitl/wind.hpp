// Where the wind model of section 4.3.1 plugs into the plant.
#pragma once

#include <array>

#include "sitl/rigid_body.hpp"

namespace windhover::sitl {

class WindModel {
 public:
  virtual ~WindModel() = default;
  /// Called once at the start of each control period [t, t + Ts): where a stochastic model
  /// draws its noise, so the disturbance is piecewise smooth within a period.
  virtual void begin_period(double t_s) noexcept = 0;
  /// dist_w X, Y, Z of (37)-(39) [m/s^2] at time t for state x and total mass m; evaluated at
  /// every integrator stage.
  virtual std::array<double, 3> disturbance_mps2(double t_s, const State& x,
                                                 double mass_kg) const noexcept = 0;
};

/// No wind.
class CalmAir final : public WindModel {
 public:
  void begin_period(double) noexcept override {}
  std::array<double, 3> disturbance_mps2(double, const State&, double) const noexcept override {
    return {};
  }
};

}  // namespace windhover::sitl
