// windhover-navlog's flight with its shadow EKFs (navlog_flight.hpp).
#include "tools/lib/navlog/navlog_flight.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "firmware/app/flight_task.hpp"
#include "firmware/app/nav_input.hpp"
#include "firmware/control/period.hpp"
#include "hal/bus_observer.hpp"

namespace wt = windhover::tools;
namespace app = windhover::app;
namespace nav = windhover::nav;
namespace sitl = windhover::sitl;
using windhover::Real;
using windhover::tools::navlog::kGnssLatency_s;
using windhover::tools::navlog::kRadToDeg;
using windhover::tools::navlog::norm3;
using windhover::tools::navlog::ShadowTick;

namespace {

constexpr std::uint32_t kFix2TypeId = 1063;  // uavcan.equipment.gnss.Fix2
constexpr auto kAttI = static_cast<std::size_t>(nav::kAtt);
constexpr auto kPosI = static_cast<std::size_t>(nav::kPos);
constexpr auto kGyroBiasI = static_cast<std::size_t>(nav::kGyroBias);
constexpr auto kAccelBiasI = static_cast<std::size_t>(nav::kAccelBias);

sitl::Mat3 dcm_of(const nav::Quat& q) {
  const nav::Mat3 r = nav::rotation(q);
  sitl::Mat3 m{};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) m[i][j] = static_cast<double>(r[i][j]);
  return m;
}

/// The EKF's body-frame attitude error: q_true = q_est (x) exp(e), e = log(R_est^T R_true).
sitl::Vec3 attitude_error(const nav::Quat& est, const sitl::Vec3& true_att_rad) {
  return sitl::log_so3(sitl::mul(sitl::transpose(dcm_of(est)), sitl::attitude_dcm(true_att_rad)));
}


/// e^T P_b^-1 e for the 3x3 block of P starting at `first` (Cramer's rule; the block is positive
/// definite, its determinant far from 0 at these variances).
double nees3(const nav::Covariance& p, int first, const sitl::Vec3& e) {
  const auto f = static_cast<std::size_t>(first);
  double a[3][3];
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) a[i][j] = static_cast<double>(p[f + i][f + j]);
  const double c00 = a[1][1] * a[2][2] - a[1][2] * a[2][1];
  const double c01 = a[1][2] * a[2][0] - a[1][0] * a[2][2];
  const double c02 = a[1][0] * a[2][1] - a[1][1] * a[2][0];
  const double det = a[0][0] * c00 + a[0][1] * c01 + a[0][2] * c02;
  const double inv[3][3] = {{c00 / det, (a[0][2] * a[2][1] - a[0][1] * a[2][2]) / det, (a[0][1] * a[1][2] - a[0][2] * a[1][1]) / det},
                            {c01 / det, (a[0][0] * a[2][2] - a[0][2] * a[2][0]) / det, (a[0][2] * a[1][0] - a[0][0] * a[1][2]) / det},
                            {c02 / det, (a[0][1] * a[2][0] - a[0][0] * a[2][1]) / det, (a[0][0] * a[1][1] - a[0][1] * a[1][0]) / det}};
  double s = 0.0;
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) s += e[i] * inv[i][j] * e[j];
  return s;
}

/// A NavInput that does not fly: it reads the plant's frames off the bus.
struct Shadow {
  std::string name;
  std::unique_ptr<app::NavInput> in;
  double drop_fix2_from_s = -1.0, drop_fix2_to_s = -1.0;  ///< arrival times of dropped Fix2 frames
};

class ShadowFeed final : public windhover::hal::BusObserver {
 public:
  explicit ShadowFeed(std::vector<Shadow>& shadows) : shadows_(shadows) {}
  void on_frame(const windhover::hal::ReceivedFrame& rf, std::size_t sender_port) noexcept override {
    if (sender_port != 0) return;  // port 0 is the plant's (LockstepFlight attaches it first)
    const bool fix2 = rf.frame.extended && ((rf.frame.id >> 8) & 0xFFFFu) == kFix2TypeId;
    const double t = static_cast<double>(rf.timestamp_us) * 1e-6;
    for (Shadow& s : shadows_) {
      if (fix2 && t >= s.drop_fix2_from_s && t < s.drop_fix2_to_s) continue;
      s.in->on_frame(rf);
    }
  }

 private:
  std::vector<Shadow>& shadows_;
};


/// NEES of position, velocity and attitude of an EKF's horizon against the truth at its time.
std::array<double, 3> horizon_nees(const nav::Ekf& ekf, const std::vector<sitl::State>& history) {
  const std::uint64_t hk = ekf.horizon_time_us() / windhover::control::kTs_us;
  const sitl::State& h = history.at(hk);
  const nav::Nominal& x = ekf.horizon_state();
  sitl::Vec3 ep{}, ev{};
  for (std::size_t i = 0; i < 3; ++i) {
    ep[i] = h.pos_m[i] - static_cast<double>(x.pos_m[i]);
    ev[i] = h.vel_mps[i] - static_cast<double>(x.vel_mps[i]);
  }
  const nav::Covariance& p = ekf.covariance();
  return {nees3(p, nav::kPos, ep), nees3(p, nav::kVel, ev), nees3(p, nav::kAtt, attitude_error(x.att, h.att_rad))};
}

class Logger final : public wt::RunObserver {
  wt::LockstepFlight& flight_;
  std::vector<Shadow>& shadows_;
  std::FILE* csv_;
  std::vector<sitl::State> history_;

 public:
  Logger(wt::LockstepFlight& flight, std::vector<Shadow>& shadows, std::FILE* csv)
      : flight_(flight), shadows_(shadows), csv_(csv), shadow_ticks_(shadows.size()) {
    if (csv_ != nullptr) {
      std::fprintf(csv_,
                   "t_s,x,y,z,vx,vy,vz,phi,theta,psi,x_est,y_est,z_est,vx_est,vy_est,vz_est,phi_est,theta_est,psi_est,"
                   "horizon_t_s,sd_att_x,sd_att_y,sd_att_z,sd_vx,sd_vy,sd_vz,sd_x,sd_y,sd_z,"
                   "nees_pos,nees_vel,nees_att,att_err_deg,"
                   "bg_x,bg_y,bg_z,bg_true_x,bg_true_y,bg_true_z,ba_x,ba_y,ba_z,ba_true_x,ba_true_y,ba_true_z,"
                   "gnss_fresh,gnss_t_valid_s,gnss_x,gnss_y,gnss_z,gnss_vx,gnss_vy,gnss_vz,gnss_bias_x,gnss_bias_y,gnss_bias_z,"
                   "innov_t_s,innov_0,innov_1,innov_2,innov_3,innov_4,innov_5,"
                   "innov_var_0,innov_var_1,innov_var_2,innov_var_3,innov_var_4,innov_var_5,"
                   "rejected,resets,health\n");
    }
  }

  void on_tick(const wt::TickRecord& r) override {
    history_.push_back(r.state);
    if (r.fc == nullptr) return;
    for (std::size_t i = 0; i < shadows_.size(); ++i) shadow_step(i, r);
    const app::NavInput& in = flight_.task().nav();
    if (!in.initialised()) return;
    const nav::Ekf& ekf = in.ekf();
    const nav::NavState& s = ekf.state();
    // The horizon against the truth at its time.
    const std::uint64_t hk = ekf.horizon_time_us() / windhover::control::kTs_us;
    const sitl::State& h = history_.at(hk);
    const nav::Nominal& x = ekf.horizon_state();
    sitl::Vec3 ep{}, ev{};
    for (std::size_t i = 0; i < 3; ++i) {
      ep[i] = h.pos_m[i] - static_cast<double>(x.pos_m[i]);
      ev[i] = h.vel_mps[i] - static_cast<double>(x.vel_mps[i]);
    }
    const sitl::Vec3 ea = attitude_error(x.att, h.att_rad);
    const nav::Covariance& p = ekf.covariance();
    const double np = nees3(p, nav::kPos, ep), nv = nees3(p, nav::kVel, ev), na = nees3(p, nav::kAtt, ea);
    if (r.t_s >= opt_nees_from_s) {
      nees_t_.push_back(r.t_s);
      nees_pos_.push_back(np);
      nees_vel_.push_back(nv);
      nees_att_.push_back(na);
      double dp = 0.0;
      for (std::size_t i = 0; i < 3; ++i) dp += std::pow(static_cast<double>(s.pos_m[i]) - r.state.pos_m[i], 2);
      sum_pos2_ += dp;
      ++rms_n_;
    }
    const sitl::Plant& plant = flight_.plant();
    bg_true_ = plant.sensors().imu().gyro_bias_radps();
    ba_true_ = plant.sensors().imu().accel_bias_mps2();
    for (std::size_t i = 0; i < 3; ++i) {
      bg_est_[i] = static_cast<double>(x.gyro_bias_radps[i]);
      ba_est_[i] = static_cast<double>(x.accel_bias_mps2[i]);
      bg_sd_[i] = std::sqrt(static_cast<double>(p[kGyroBiasI + i][kGyroBiasI + i]));
      ba_sd_[i] = std::sqrt(static_cast<double>(p[kAccelBiasI + i][kAccelBiasI + i]));
    }
    if (csv_ == nullptr) return;
    const std::array<Real, 3> att = app::plant_attitude_rad(s.att);
    const sitl::SensorOutput& so = plant.sensors().output();
    const sitl::Vec3 gb = plant.sensors().gnss().bias_m();
    const bool gnss = plant.sensors().params().gnss.enabled;
    const nav::Sensor aid = gnss ? nav::Sensor::gnss : nav::Sensor::mocap;
    const nav::Innovation& inn = ekf.innovation(aid);
    const nav::SensorCounters& c = ekf.counters().sensor[static_cast<std::size_t>(aid)];
    std::fprintf(csv_, "%.2f", r.t_s);
    for (const double v : r.state.pos_m) std::fprintf(csv_, ",%.6f", v);
    for (const double v : r.state.vel_mps) std::fprintf(csv_, ",%.6f", v);
    for (const double v : r.state.att_rad) std::fprintf(csv_, ",%.7f", v);
    for (const Real v : s.pos_m) std::fprintf(csv_, ",%.6f", static_cast<double>(v));
    for (const Real v : s.vel_mps) std::fprintf(csv_, ",%.6f", static_cast<double>(v));
    for (const Real v : att) std::fprintf(csv_, ",%.7f", static_cast<double>(v));
    std::fprintf(csv_, ",%.2f", static_cast<double>(hk) * 0.01);
    for (std::size_t i = kAttI; i < kAttI + 9; ++i) std::fprintf(csv_, ",%.6g", std::sqrt(static_cast<double>(p[i][i])));
    std::fprintf(csv_, ",%.4g,%.4g,%.4g,%.5g", np, nv, na, norm3(attitude_error(s.att, r.state.att_rad)) * kRadToDeg);
    for (std::size_t i = 0; i < 3; ++i) std::fprintf(csv_, ",%.6g", bg_est_[i]);
    for (std::size_t i = 0; i < 3; ++i) std::fprintf(csv_, ",%.6g", bg_true_[i]);
    for (std::size_t i = 0; i < 3; ++i) std::fprintf(csv_, ",%.6g", ba_est_[i]);
    for (std::size_t i = 0; i < 3; ++i) std::fprintf(csv_, ",%.6g", ba_true_[i]);
    std::fprintf(csv_, ",%d,%.2f", so.gnss.fresh ? 1 : 0, so.gnss.t_valid_s);
    for (const double v : so.gnss.pos_m) std::fprintf(csv_, ",%.4f", v);
    for (const double v : so.gnss.vel_mps) std::fprintf(csv_, ",%.4f", v);
    for (const double v : gb) std::fprintf(csv_, ",%.4f", v);
    std::fprintf(csv_, ",%.2f", static_cast<double>(inn.time_us) * 1e-6);
    for (const Real v : inn.value) std::fprintf(csv_, ",%.5g", static_cast<double>(v));
    for (const Real v : inn.variance) std::fprintf(csv_, ",%.5g", static_cast<double>(v));
    std::fprintf(csv_, ",%u,%u,%u\n", c.rejected_gate, c.resets, ekf.health().flags);
  }

  void shadow_step(std::size_t i, const wt::TickRecord& r) {
    app::NavInput& in = *shadows_[i].in;
    windhover::can::SensorSample ignored;
    (void)in.take(ignored);
    in.update();
    if (!in.initialised()) return;
    const nav::NavState& s = in.ekf().state();
    ShadowTick t{};
    t.t_s = r.t_s;
    const sitl::Vec3 gb = flight_.plant().sensors().gnss().bias_m();
    for (std::size_t k = 0; k < 3; ++k) {
      t.pos_err[k] = static_cast<double>(s.pos_m[k]) - r.state.pos_m[k];
      t.vel_err[k] = static_cast<double>(s.vel_mps[k]) - r.state.vel_mps[k];
      t.pos_err_less_bias[k] = t.pos_err[k] - gb[k];
    }
    t.att_err = attitude_error(s.att, r.state.att_rad);
    const std::array<double, 3> nees = horizon_nees(in.ekf(), history_);
    t.nees_pos = nees[0];
    t.nees_vel = nees[1];
    t.nees_att = nees[2];
    const nav::Covariance& p = in.ekf().covariance();
    t.pos_sigma_h = std::sqrt(static_cast<double>(p[kPosI][kPosI] + p[kPosI + 1][kPosI + 1]));
    shadow_ticks_[i].push_back(t);
  }

  double opt_nees_from_s = 1.0;
  std::vector<double> nees_t_, nees_pos_, nees_vel_, nees_att_;
  double sum_pos2_ = 0.0;
  std::uint64_t rms_n_ = 0;
  sitl::Vec3 bg_true_{}, ba_true_{}, bg_est_{}, ba_est_{}, bg_sd_{}, ba_sd_{};
  std::vector<std::vector<ShadowTick>> shadow_ticks_;
};

}  // namespace

namespace windhover::tools::navlog {

Run fly(const Scenario& sc, const Settings& o, std::FILE* csv) {
  app::NavConfig base = wt::nav_config(sc);
  if (o.gnss_sigma_h_m > 0.0) base.gnss_pos_h_m = static_cast<Real>(o.gnss_sigma_h_m);
  if (o.gnss_sigma_v_m > 0.0) base.gnss_pos_v_m = static_cast<Real>(o.gnss_sigma_v_m);
  std::vector<Shadow> shadows;
  {
    app::NavConfig c = base;
    // The same rotation on each plant angle, about 30 deg in all (reported as measured).
    const double per_axis = o.att_error_deg / std::sqrt(3.0) / kRadToDeg;
    for (std::size_t i = 0; i < 3; ++i) c.init_att_rad[i] += static_cast<Real>(per_axis);
    c.init_att_sigma_rad = static_cast<Real>(o.att_error_deg / kRadToDeg);
    shadows.push_back({"att30", std::make_unique<app::NavInput>(c)});
  }
  const bool gnss = sc.sensors.gnss.enabled;
  if (gnss) {
    Shadow s{"outage", std::make_unique<app::NavInput>(base)};
    s.drop_fix2_from_s = o.outage_from_s + kGnssLatency_s;
    s.drop_fix2_to_s = o.outage_from_s + o.outage_s + kGnssLatency_s;
    shadows.push_back(std::move(s));
    app::NavConfig c = base;
    c.delay_compensation = false;
    c.horizon_periods = 0;
    shadows.push_back({"nodelay", std::make_unique<app::NavInput>(c)});
    shadows.push_back({"delayed", std::make_unique<app::NavInput>(base)});  // the same frames, compensated
  }

  Run out;
  {
    const auto flight = std::make_unique<wt::LockstepFlight>(sc);
    Logger log(*flight, shadows, csv);
    log.opt_nees_from_s = o.nees_from_s;
    ShadowFeed feed(shadows);
    out.run = flight->run(&log, &feed);
    out.nees_pos = std::move(log.nees_pos_);
    out.nees_vel = std::move(log.nees_vel_);
    out.nees_att = std::move(log.nees_att_);
    out.pos_rms_m = log.rms_n_ > 0 ? std::sqrt(log.sum_pos2_ / static_cast<double>(log.rms_n_)) : 0.0;
    out.bg_true = log.bg_true_;
    out.ba_true = log.ba_true_;
    out.bg_est = log.bg_est_;
    out.ba_est = log.ba_est_;
    out.bg_sd = log.bg_sd_;
    out.ba_sd = log.ba_sd_;
    for (std::size_t i = 0; i < shadows.size(); ++i) {
      const nav::SensorCounters& c = shadows[i].in->ekf().counters().sensor[0];
      out.shadows.push_back({shadows[i].name, std::move(log.shadow_ticks_[i]), c.rejected_gate, c.fused});
    }
  }
  return out;
}

}  // namespace windhover::tools::navlog
