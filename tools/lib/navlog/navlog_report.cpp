// windhover-navlog's report (navlog_report.hpp).
#include "tools/lib/navlog/navlog_report.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "tools/lib/runner/summary.hpp"

namespace sitl = windhover::sitl;
using windhover::tools::navlog::kGnssLatency_s;
using windhover::tools::navlog::kRadToDeg;
using windhover::tools::navlog::norm3;
using windhover::tools::navlog::ShadowTick;

namespace {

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

namespace windhover::tools::navlog {

nlohmann::json to_json(const Scenario& sc, const Settings& o, const Run& r) {
  nlohmann::json out;
  out["run"] = run_json(sc, r.run);
  out["nees"] = {{"from_s", o.nees_from_s}, {"pos", r.nees_pos}, {"vel", r.nees_vel}, {"att", r.nees_att}};
  out["pos_rms_from_1s_m"] = r.pos_rms_m;
  out["bias"] = {{"gyro_est_radps", vec_json(r.bg_est)},    {"gyro_true_radps", vec_json(r.bg_true)},
                 {"gyro_sigma_radps", vec_json(r.bg_sd)},   {"accel_est_mps2", vec_json(r.ba_est)},
                 {"accel_true_mps2", vec_json(r.ba_true)}, {"accel_sigma_mps2", vec_json(r.ba_sd)}};
  nlohmann::json sh = nlohmann::json::object();
  for (const ShadowTrack& s : r.shadows) {
    const std::vector<ShadowTick>& t = s.ticks;
    if (s.name == "att30") sh["att30"] = att30_json(t);
    if (s.name == "outage") sh["outage"] = outage_json(t, o.outage_from_s, o.outage_from_s + o.outage_s);
    if (s.name == "nodelay" || s.name == "delayed") {
      sh[s.name] = {{"pos_rms_from_1s_m", rms_from(t, o.nees_from_s, &ShadowTick::pos_err)},
                    {"pos_less_gnss_bias_rms_from_1s_m", rms_from(t, o.nees_from_s, &ShadowTick::pos_err_less_bias)},
                    {"vel_rms_from_1s_mps", rms_from(t, o.nees_from_s, &ShadowTick::vel_err)},
                    {"nees_mean", nees_json(t, o.nees_from_s)},
                    {"gnss_rejected_gate", s.gnss_rejected_gate}, {"gnss_fused", s.gnss_fused}};
    }
  }
  out["shadows"] = sh;
  return out;
}

void print_report(std::FILE* out, bool json, const Scenario& sc, const Settings& o, const Run& r) {
  const nlohmann::json j = to_json(sc, o, r);
  if (json) {
    std::fprintf(out, "%s\n", j.dump().c_str());
  } else {
    std::fprintf(out, "windhover-navlog: MSE_T %.4f, EKF position RMS %.4f m, failsafe %s\n", r.run.metrics.mse_t,
                 j["pos_rms_from_1s_m"].get<double>(), j["run"]["failsafe"]["level"].get<std::string>().c_str());
  }
}

}  // namespace windhover::tools::navlog
