// windhover-navlog: one lockstep flight on real sensors (windhover-sim's flight, the same
// scenario flags) with the onboard EKF held against the plant's truth at every tick, and three
// shadow EKFs fed the same sensor frames off the bus, which do not fly the vehicle:
//   att30    started with a 30 deg attitude error (and told so);
//   outage   without GNSS for 5 s (the Fix2 transfers of the window dropped);
//   nodelay  fusing every sample on arrival, as if valid then (no delayed horizon).
// --csv writes one row per tick (truth, estimate, the horizon's covariance and NEES, the GNSS
// fixes, the innovations); --json one object with the per-tick NEES and the shadows' numbers,
// which tools/scripts/campaign/nav_consistency.py gathers over seeds (docs/estimator.md, "On
// the plant's sensors"). NEES is taken on the horizon, where the covariance is: the error of
// the horizon's state against the truth at the horizon's time.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "firmware/app/flight_task.hpp"
#include "firmware/app/nav_input.hpp"
#include "firmware/control/period.hpp"
#include "hal/bus_observer.hpp"
#include "sitl/sensors/rotation.hpp"
#include "tools/lib/cli/cli_parse.hpp"
#include "tools/lib/cli/scenario_cli.hpp"
#include "tools/lib/runner/lockstep_flight.hpp"
#include "tools/lib/runner/summary.hpp"

namespace wt = windhover::tools;
namespace app = windhover::app;
namespace nav = windhover::nav;
namespace sitl = windhover::sitl;
using windhover::Real;

namespace {

constexpr double kRadToDeg = 57.29577951308232;
constexpr std::uint32_t kFix2TypeId = 1063;  // uavcan.equipment.gnss.Fix2
constexpr double kGnssLatency_s = 0.12;      // the gnss profile's (docs/model.md "GNSS")
constexpr auto kAttI = static_cast<std::size_t>(nav::kAtt);
constexpr auto kPosI = static_cast<std::size_t>(nav::kPos);
constexpr auto kGyroBiasI = static_cast<std::size_t>(nav::kGyroBias);
constexpr auto kAccelBiasI = static_cast<std::size_t>(nav::kAccelBias);

struct Options {
  double att_error_deg = 30.0;
  double outage_from_s = 7.0;
  double gnss_sigma_h_m = -1.0, gnss_sigma_v_m = -1.0;  ///< the shadows' GNSS sigma (< 0: the flight's)
  double outage_s = 5.0;
  double nees_from_s = 1.0;  ///< NEES and RMS are taken from here on (after the initial transient)
  std::string csv_path;
  bool json = false;
};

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

double norm3(const sitl::Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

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

struct ShadowTick {
  double t_s;
  sitl::Vec3 pos_err, vel_err, att_err;  ///< output against the truth now
  sitl::Vec3 pos_err_less_bias;          ///< output against the truth plus the receiver's bias
  double pos_sigma_h;                    ///< the horizon's horizontal position sigma
  double nees_pos, nees_vel, nees_att;   ///< on the horizon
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

nlohmann::json vec_json(const sitl::Vec3& v) { return nlohmann::json::array({v[0], v[1], v[2]}); }

/// att30: when the attitude error fell below 2 deg for good, and its size after 5 s and at the end.
nlohmann::json att30_json(const std::vector<ShadowTick>& ticks) {
  double below_from = -1.0, max_after_5 = 0.0, first = 0.0;
  for (const ShadowTick& t : ticks) {
    const double e = norm3(t.att_err) * kRadToDeg;
    if (&t == &ticks.front()) first = e;
    if (e >= 2.0) below_from = -1.0;
    else if (below_from < 0.0) below_from = t.t_s;
    if (t.t_s >= 5.0) max_after_5 = std::fmax(max_after_5, e);
  }
  return {{"initial_error_deg", first},
          {"below_2deg_from_s", below_from < 0.0 ? nlohmann::json(nullptr) : nlohmann::json(below_from)},
          {"max_error_after_5s_deg", max_after_5},
          {"final_error_deg", ticks.empty() ? 0.0 : norm3(ticks.back().att_err) * kRadToDeg}};
}

/// outage: the horizontal error's growth over the window (largest inside it less the error at
/// its start) and the filter's own horizontal sigma at the end of the window.
nlohmann::json outage_json(const std::vector<ShadowTick>& ticks, double from_s, double to_s) {
  double at_start = -1.0, max_in = 0.0, sigma_end = 0.0, after = 0.0;
  for (const ShadowTick& t : ticks) {
    const double eh = std::hypot(t.pos_err[0], t.pos_err[1]);
    if (t.t_s >= from_s && at_start < 0.0) at_start = eh;
    if (t.t_s >= from_s && t.t_s < to_s + kGnssLatency_s) {
      max_in = std::fmax(max_in, eh);
      sigma_end = t.pos_sigma_h;
    }
    if (t.t_s >= to_s + 1.0 && after == 0.0) after = eh;
  }
  return {{"from_s", from_s}, {"to_s", to_s}, {"error_at_start_m", at_start}, {"max_error_in_window_m", max_in},
          {"drift_m", max_in - at_start}, {"sigma_h_at_end_m", sigma_end}, {"error_1s_after_m", after}};
}

/// RMS of |v| over the ticks from from_s, v one of ShadowTick's error vectors.
double rms_from(const std::vector<ShadowTick>& ticks, double from_s, sitl::Vec3 ShadowTick::*v) {
  double s = 0.0;
  int n = 0;
  for (const ShadowTick& t : ticks) {
    if (t.t_s < from_s) continue;
    const sitl::Vec3& e = t.*v;
    s += e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
    ++n;
  }
  return n > 0 ? std::sqrt(s / n) : 0.0;
}

/// The time-averages of a shadow's horizon NEES from from_s.
nlohmann::json nees_json(const std::vector<ShadowTick>& ticks, double from_s) {
  double p = 0.0, v = 0.0, a = 0.0;
  int n = 0;
  for (const ShadowTick& t : ticks) {
    if (t.t_s < from_s) continue;
    p += t.nees_pos;
    v += t.nees_vel;
    a += t.nees_att;
    ++n;
  }
  if (n == 0) return nullptr;
  return {{"pos", p / n}, {"vel", v / n}, {"att", a / n}};
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App cli{"windhover-navlog: one lockstep flight on real sensors (--sensors mocap|gnss) with the "
               "onboard EKF against the plant's truth every tick, and shadow EKFs on the same frames "
               "(30 deg initial attitude error, a 5 s GNSS outage, no delay compensation)."};
  wt::ScenarioFlags flags;
  wt::add_scenario_flags(cli, flags);
  cli.add_option("--csv", o.csv_path, "write one row per tick to FILE");
  cli.add_flag("--json", o.json, "print one JSON object on stdout (the flight's summary, NEES, shadows)");
  cli.add_option("--att-error-deg", o.att_error_deg, "the att30 shadow's initial attitude error [deg]")
      ->check(CLI::Range(1.0, 90.0));
  cli.add_option("--outage-from", o.outage_from_s, "the outage shadow's GNSS outage start [s]")->check(CLI::Range(0.0, 1e4));
  cli.add_option("--outage-s", o.outage_s, "the outage's length [s]")->check(CLI::Range(0.1, 1e4));
  cli.add_option("--shadow-gnss-sigma-h", o.gnss_sigma_h_m,
                 "the GNSS horizontal position sigma the shadows assume [m] (default: the flight's)")
      ->check(CLI::Range(0.01, 100.0));
  cli.add_option("--shadow-gnss-sigma-v", o.gnss_sigma_v_m,
                 "the GNSS vertical position sigma the shadows assume [m] (default: the flight's)")
      ->check(CLI::Range(0.01, 100.0));
  const wt::CliParse parsed = wt::parse_cli(cli, argc, argv);
  if (!parsed.run) return wt::finish(parsed);
  const wt::Scenario sc = wt::to_scenario(flags);
  if (!sc.sensors.any()) {
    std::fprintf(stderr, "windhover-navlog: needs --sensors mocap or gnss (ideal flies without the EKF)\n");
    return 2;
  }
  std::FILE* csv = nullptr;
  if (!o.csv_path.empty()) {
    csv = std::fopen(o.csv_path.c_str(), "w");
    if (csv == nullptr) {
      std::fprintf(stderr, "windhover-navlog: cannot write --csv %s\n", o.csv_path.c_str());
      return 2;
    }
  }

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

  wt::RunResult r;
  nlohmann::json out;
  {
    const auto flight = std::make_unique<wt::LockstepFlight>(sc);
    Logger log(*flight, shadows, csv);
    log.opt_nees_from_s = o.nees_from_s;
    ShadowFeed feed(shadows);
    r = flight->run(&log, &feed);
    out["run"] = wt::run_json(sc, r);
    out["nees"] = {{"from_s", o.nees_from_s}, {"pos", log.nees_pos_}, {"vel", log.nees_vel_}, {"att", log.nees_att_}};
    out["pos_rms_from_1s_m"] = log.rms_n_ > 0 ? std::sqrt(log.sum_pos2_ / static_cast<double>(log.rms_n_)) : 0.0;
    out["bias"] = {{"gyro_est_radps", vec_json(log.bg_est_)},    {"gyro_true_radps", vec_json(log.bg_true_)},
                   {"gyro_sigma_radps", vec_json(log.bg_sd_)},   {"accel_est_mps2", vec_json(log.ba_est_)},
                   {"accel_true_mps2", vec_json(log.ba_true_)}, {"accel_sigma_mps2", vec_json(log.ba_sd_)}};
    nlohmann::json sh = nlohmann::json::object();
    for (std::size_t i = 0; i < shadows.size(); ++i) {
      const std::vector<ShadowTick>& t = log.shadow_ticks_[i];
      if (shadows[i].name == "att30") sh["att30"] = att30_json(t);
      if (shadows[i].name == "outage") sh["outage"] = outage_json(t, o.outage_from_s, o.outage_from_s + o.outage_s);
      if (shadows[i].name == "nodelay" || shadows[i].name == "delayed") {
        const nav::SensorCounters& c = shadows[i].in->ekf().counters().sensor[0];
        sh[shadows[i].name] = {{"pos_rms_from_1s_m", rms_from(t, o.nees_from_s, &ShadowTick::pos_err)},
                               {"pos_less_gnss_bias_rms_from_1s_m", rms_from(t, o.nees_from_s, &ShadowTick::pos_err_less_bias)},
                               {"vel_rms_from_1s_mps", rms_from(t, o.nees_from_s, &ShadowTick::vel_err)},
                               {"nees_mean", nees_json(t, o.nees_from_s)},
                               {"gnss_rejected_gate", c.rejected_gate}, {"gnss_fused", c.fused}};
      }
    }
    out["shadows"] = sh;
  }
  if (csv != nullptr && std::fclose(csv) != 0) {
    std::fprintf(stderr, "windhover-navlog: cannot write --csv %s\n", o.csv_path.c_str());
    return 2;
  }
  if (o.json) {
    std::printf("%s\n", out.dump().c_str());
  } else {
    std::printf("windhover-navlog: MSE_T %.4f, EKF position RMS %.4f m, failsafe %s\n", r.metrics.mse_t,
                out["pos_rms_from_1s_m"].get<double>(), out["run"]["failsafe"]["level"].get<std::string>().c_str());
  }
  return 0;
}
