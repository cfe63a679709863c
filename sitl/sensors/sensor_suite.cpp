#include "sitl/sensors/sensor_suite.hpp"

namespace windhover::sitl {

namespace {

// One stream per sensor (noise_process.hpp).
enum Stream : std::uint64_t { kImuStream = 1, kGnssStream, kMocapStream, kBaroStream, kMagStream };

std::uint32_t periods_of(double s, double period_s) noexcept {
  std::uint32_t n = 0;
  return whole_periods(s, period_s, n) ? n : 0U;
}
std::uint32_t every_of(double rate_hz, double period_s) noexcept {
  const std::uint32_t n = rate_hz > 0.0 ? periods_of(1.0 / rate_hz, period_s) : 0U;
  return n == 0 ? 1U : n;
}

}  // namespace

SensorSuite::SensorSuite(const SensorSuiteParams& p, double period_s, unsigned substeps,
                         const State& initial, const SensorFaults& faults) noexcept
    : p_(p),
      period_s_(period_s),
      step_s_(period_s / static_cast<double>(substeps)),
      faults_(faults),
      active_(p.any()),
      imu_s_{p.imu.enabled, 1, periods_of(p.imu.latency_s, period_s)},
      gnss_s_{p.gnss.enabled, every_of(p.gnss.rate_hz, period_s), periods_of(p.gnss.latency_s, period_s)},
      mocap_s_{p.mocap.enabled, every_of(p.mocap.rate_hz, period_s), periods_of(p.mocap.latency_s, period_s)},
      baro_s_{p.baro.enabled, every_of(p.baro.rate_hz, period_s), periods_of(p.baro.latency_s, period_s)},
      mag_s_{p.mag.enabled, every_of(p.mag.rate_hz, period_s), periods_of(p.mag.latency_s, period_s)},
      imu_(p.imu, sensor_stream_seed(p.seed, kImuStream), period_s / static_cast<double>(substeps)),
      gnss_(p.gnss, sensor_stream_seed(p.seed, kGnssStream), static_cast<double>(gnss_s_.every) * period_s),
      mocap_(p.mocap, sensor_stream_seed(p.seed, kMocapStream)),
      baro_(p.baro, sensor_stream_seed(p.seed, kBaroStream), static_cast<double>(baro_s_.every) * period_s),
      mag_(p.mag, sensor_stream_seed(p.seed, kMagStream), static_cast<double>(mag_s_.every) * period_s) {
  if (!active_) return;
  history_[0] = initial;
  sample_aiding(0);
}

bool SensorSuite::due(const Schedule& s, std::uint64_t tick) noexcept {
  return s.enabled && tick % s.every == 0 && tick >= s.latency;
}

void SensorSuite::begin_period() noexcept {
  step_in_period_ = 0;
  if (imu_s_.enabled) imu_.begin_period();
}

void SensorSuite::on_step(const State& x0, const State& x1) noexcept {
  if (!imu_s_.enabled) return;
  if (faults_.count != 0) {
    const double t = static_cast<double>(period_start_tick_) * period_s_ +
                     static_cast<double>(step_in_period_) * step_s_;
    const ImuFaultState f = imu_faults_at(faults_, t);
    if (f.any) ++fault_cnt_.imu_steps;
    imu_.set_faults(f);
  }
  ++step_in_period_;
  imu_.sample_step(x0, x1);
}

void SensorSuite::end_period(std::uint64_t tick, const State& x) noexcept {
  period_start_tick_ = tick;
  if (!active_) return;
  history_[tick % kHistory] = x;
  out_.imu.fresh = false;
  if (imu_s_.enabled) {
    imu_queue_[tick % kImuQueue] = imu_.end_period(static_cast<double>(tick) * period_s_);
    // The deltas of the period that ended latency periods ago (tick 0 has none).
    if (tick >= 1 + static_cast<std::uint64_t>(imu_s_.latency)) out_.imu = imu_queue_[(tick - imu_s_.latency) % kImuQueue];
  }
  sample_aiding(tick);
}

void SensorSuite::sample_aiding(std::uint64_t tick) noexcept {
  out_.tick = tick;
  out_.t_s = static_cast<double>(tick) * period_s_;
  out_.gnss.fresh = out_.mocap.fresh = out_.baro.fresh = out_.mag.fresh = false;
  const auto valid = [&](const Schedule& s, std::uint64_t& k) {
    if (!due(s, tick)) return false;
    k = tick - s.latency;
    return true;
  };
  std::uint64_t k = 0;
  if (valid(gnss_s_, k)) {
    const double t = static_cast<double>(k) * period_s_;
    // The receiver's errors run on during an outage; only the fix is missing.
    const GnssSample s = gnss_.measure(history_[k % kHistory], t);
    // A gnss-outage fault is timed by the tick the fix would be sent (sensor_faults.hpp).
    if (gnss_outage_at(faults_, out_.t_s)) {
      ++fault_cnt_.fixes_withheld;
    } else if (!gnss_.in_outage(t)) {
      out_.gnss = s;
    }
  }
  if (valid(mocap_s_, k)) out_.mocap = mocap_.measure(history_[k % kHistory], static_cast<double>(k) * period_s_);
  double fault = 0.0;
  if (valid(baro_s_, k)) {
    out_.baro = baro_.measure(history_[k % kHistory], static_cast<double>(k) * period_s_);
    if (baro_step_at(faults_, out_.t_s, fault)) {
      out_.baro.altitude_m += fault;
      out_.baro.pressure_pa = isa_pressure_pa(p_.baro.ground_pressure_pa, p_.baro.temperature_k, out_.baro.altitude_m);
      ++fault_cnt_.baro_samples;
    }
  }
  if (valid(mag_s_, k)) {
    out_.mag = mag_.measure(history_[k % kHistory], static_cast<double>(k) * period_s_);
    if (mag_interference_at(faults_, out_.t_s, fault)) {
      out_.mag.field_gauss[0] += fault;  // along the body X axis
      ++fault_cnt_.mag_samples;
    }
  }
}

}  // namespace windhover::sitl
