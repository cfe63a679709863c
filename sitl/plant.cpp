#include "sitl/plant.hpp"

#include <algorithm>

namespace windhover::sitl {

namespace {
GroundParams ground_of(const PlantConfig& c) noexcept {
  GroundParams g = c.ground;
  g.rim_radius_m = c.airframe.arm_m;
  return g;
}
}  // namespace

Plant::Plant(const PlantConfig& config, WindModel& wind) noexcept
    : cfg_(config), wind_(wind), x_(config.initial), ground_(ground_of(config)),
      sensor_rng_(config.sensor_noise.seed),
      sensors_(config.sensors, config.period_s, config.substeps, config.initial, config.sensor_faults) {
  const State start = x_;
  ground_.apply(start, 0.0, 0.0, x_);  // a start on (or under) the ground settles on it
  draw_sensor_error();
}

void Plant::draw_sensor_error() noexcept {
  const SensorNoise& n = cfg_.sensor_noise;
  if (!n.any()) return;
  const double sigma[5] = {n.pos_m, n.vel_mps, n.acc_mps2, n.att_rad, n.rate_radps};
  for (std::size_t i = 0; i < sensor_error_.size(); ++i) sensor_error_[i] = sigma[i / 3] * sensor_rng_.next();
}

Forces Plant::forces_at(double t, const State& x) const noexcept {
  Forces f;
  f.u = u_;
  f.mass_kg = total_mass_kg(cfg_.payload, cfg_.airframe.mass_kg, t);
  f.dist_mps2 = wind_.disturbance_mps2(t, x, f.mass_kg);
  return f;
}

void Plant::step_period() noexcept {
  const double t0 = time_s();
  wind_.begin_period(t0);
  const double h = cfg_.period_s / static_cast<double>(cfg_.substeps);
  const std::array<double, 3> v0 = x_.vel_mps;
  sensors_.begin_period();
  for (unsigned j = 0; j < cfg_.substeps; ++j) {
    const double t = t0 + static_cast<double>(j) * h;
    const StateDerivative k1 = derivative(x_, forces_at(t, x_), cfg_.airframe);
    const State x2 = advance(x_, k1, 0.5 * h);
    const StateDerivative k2 = derivative(x2, forces_at(t + 0.5 * h, x2), cfg_.airframe);
    const State x3 = advance(x_, k2, 0.5 * h);
    const StateDerivative k3 = derivative(x3, forces_at(t + 0.5 * h, x3), cfg_.airframe);
    const State x4 = advance(x_, k3, h);
    const StateDerivative k4 = derivative(x4, forces_at(t + h, x4), cfg_.airframe);
    StateDerivative sum;
    for (std::size_t i = 0; i < 3; ++i) {
      sum.vel_mps[i] = (k1.vel_mps[i] + 2.0 * (k2.vel_mps[i] + k3.vel_mps[i]) + k4.vel_mps[i]) / 6.0;
      sum.acc_mps2[i] = (k1.acc_mps2[i] + 2.0 * (k2.acc_mps2[i] + k3.acc_mps2[i]) + k4.acc_mps2[i]) / 6.0;
      sum.rate_radps[i] = (k1.rate_radps[i] + 2.0 * (k2.rate_radps[i] + k3.rate_radps[i]) + k4.rate_radps[i]) / 6.0;
      sum.ang_acc_radps2[i] = (k1.ang_acc_radps2[i] + 2.0 * (k2.ang_acc_radps2[i] + k3.ang_acc_radps2[i]) +
                               k4.ang_acc_radps2[i]) / 6.0;
    }
    const State before = x_;
    x_ = advance(x_, sum, h);
    ground_.apply(before, t, h, x_);
    sensors_.on_step(before, x_);  // the IMU samples every integrator step
  }
  for (std::size_t i = 0; i < 3; ++i) mean_acc_mps2_[i] = (x_.vel_mps[i] - v0[i]) / cfg_.period_s;
  have_mean_acc_ = true;
  ++tick_;
  draw_sensor_error();
  sensors_.end_period(tick_, x_);
}

SensorReading Plant::sense() const noexcept {
  SensorReading s;
  s.pos_m = x_.pos_m;
  s.vel_mps = x_.vel_mps;
  s.att_rad = x_.att_rad;
  s.rate_radps = x_.rate_radps;
  // Before the first period there is no mean yet: report the instantaneous acceleration.
  s.acc_mps2 = have_mean_acc_ ? mean_acc_mps2_
                              : derivative(x_, forces_at(time_s(), x_), cfg_.airframe).acc_mps2;
  // ... on the ground, less what the ground holds up (it gives no downward acceleration).
  if (!have_mean_acc_ && ground_.contact().contact) s.acc_mps2[2] = std::max(s.acc_mps2[2], 0.0);
  if (cfg_.sensor_noise.any()) {
    for (std::size_t k = 0; k < 3; ++k) {
      s.pos_m[k] += sensor_error_[k];
      s.vel_mps[k] += sensor_error_[3 + k];
      s.acc_mps2[k] += sensor_error_[6 + k];
      s.att_rad[k] += sensor_error_[9 + k];
      s.rate_radps[k] += sensor_error_[12 + k];
    }
  }
  return s;
}

PlantTruth Plant::truth() const noexcept {
  const Forces f = forces_at(time_s(), x_);
  return {f.mass_kg, f.dist_mps2};
}

}  // namespace windhover::sitl
