#include "sitl/sensors/sensor_faults.hpp"

namespace windhover::sitl {

SensorFaults sensor_faults_of(const std::vector<FaultSpec>& specs) {
  SensorFaults out;
  for (const FaultSpec& s : specs) {
    if (is_sensor_model_fault(s.kind) && out.count < out.specs.size()) out.specs[out.count++] = s;
  }
  return out;
}

ImuFaultState imu_faults_at(const SensorFaults& f, double t_s) noexcept {
  ImuFaultState st;
  for (std::size_t i = 0; i < f.count; ++i) {
    const FaultSpec& s = f.specs[i];
    if (!s.active(t_s)) continue;
    if (s.kind == FaultKind::kImuBiasJump && s.axis < kImuAxisCount) {
      st.any = true;
      if (s.axis < 3) {
        st.gyro_offset_radps[s.axis] += s.bias;
      } else {
        st.accel_offset_mps2[s.axis - 3] += s.bias;
      }
    } else if (s.kind == FaultKind::kGyroStuck && s.axis < 3) {
      st.any = true;
      st.gyro_stuck[s.axis] = true;
    }
  }
  return st;
}

bool gnss_outage_at(const SensorFaults& f, double t_s) noexcept {
  for (std::size_t i = 0; i < f.count; ++i) {
    if (f.specs[i].kind == FaultKind::kGnssOutage && f.specs[i].active(t_s)) return true;
  }
  return false;
}

namespace {
bool sum_active(const SensorFaults& f, FaultKind kind, double t_s, double& sum) noexcept {
  bool any = false;
  sum = 0.0;
  for (std::size_t i = 0; i < f.count; ++i) {
    if (f.specs[i].kind == kind && f.specs[i].active(t_s)) {
      sum += f.specs[i].bias;
      any = true;
    }
  }
  return any;
}
}  // namespace

bool baro_step_at(const SensorFaults& f, double t_s, double& metres) noexcept {
  return sum_active(f, FaultKind::kBaroStep, t_s, metres);
}

bool mag_interference_at(const SensorFaults& f, double t_s, double& gauss) noexcept {
  return sum_active(f, FaultKind::kMagInterference, t_s, gauss);
}

}  // namespace windhover::sitl
