#include "tools/lib/scenario/scenario_file.hpp"
#include "tools/lib/io/input_file.hpp"

#include "sitl/fault_spec.hpp"
#include "sitl/sensors/sensor_params.hpp"
#include "tools/lib/scenario/names.hpp"

#include <array>

#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <limits>
#include <set>
#include <sstream>

namespace windhover::tools {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string fmt_num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// One TOML table being read: knows its dotted name, remembers which keys were read, and
/// turns every mistake into "FILE:LINE:COL: KEY: message".
class Reader {
 public:
  Reader(const toml::table& t, std::string prefix, const std::string& file)
      : t_(t), prefix_(std::move(prefix)), file_(file) {}

  [[noreturn]] void fail_at(const toml::source_region& where, const std::string& key,
                            const std::string& msg) const {
    std::ostringstream s;
    s << file_ << ":" << where.begin.line << ":" << where.begin.column << ": " << key << ": " << msg;
    throw ScenarioFileError(s.str());
  }
  [[noreturn]] void fail(std::string_view key, const std::string& msg) const {
    const toml::node* n = t_.get(key);
    fail_at(n != nullptr ? n->source() : t_.source(), full(key), msg);
  }
  [[nodiscard]] std::string full(std::string_view key) const {
    return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
  }
  [[nodiscard]] bool has(std::string_view key) const { return t_.contains(key); }
  [[nodiscard]] const toml::table& table() const { return t_; }

  const toml::node* node(std::string_view key) {
    used_.insert(std::string(key));
    return t_.get(key);
  }
  void require(std::string_view key) const {
    if (!t_.contains(key)) {
      fail_at(t_.source(), full(key), "required key missing" +
                                          (prefix_.empty() ? std::string() : " in [" + prefix_ + "]"));
    }
  }

  /// A number (integer or float) in [lo, hi]; nothing when absent.
  std::optional<double> number(std::string_view key, double lo, double hi) {
    const toml::node* n = node(key);
    if (n == nullptr) return std::nullopt;
    return number_of(*n, full(key), lo, hi);
  }
  double number_of(const toml::node& n, const std::string& key, double lo, double hi) const {
    double v = 0.0;
    if (const auto* i = n.as_integer()) {
      v = static_cast<double>(i->get());
    } else if (const auto* f = n.as_floating_point()) {
      v = f->get();
    } else {
      fail_at(n.source(), key, std::string("expected a number, got ") + type_name(n));
    }
    if (!std::isfinite(v) || v < lo || v > hi) {
      fail_at(n.source(), key, "out of range: " + fmt_num(v) + " is not in [" + fmt_num(lo) + ", " +
                                   fmt_num(hi) + "]");
    }
    return v;
  }
  void set(std::string_view key, double& out, double lo, double hi) {
    if (auto v = number(key, lo, hi)) out = *v;
  }
  std::optional<std::int64_t> integer(std::string_view key, std::int64_t lo, std::int64_t hi) {
    const toml::node* n = node(key);
    if (n == nullptr) return std::nullopt;
    const auto* i = n->as_integer();
    if (i == nullptr) fail(key, std::string("expected an integer, got ") + type_name(*n));
    if (i->get() < lo || i->get() > hi) {
      fail(key, "out of range: " + std::to_string(i->get()) + " is not in [" + std::to_string(lo) +
                    ", " + std::to_string(hi) + "]");
    }
    return i->get();
  }
  std::optional<bool> boolean(std::string_view key) {
    const toml::node* n = node(key);
    if (n == nullptr) return std::nullopt;
    const auto* b = n->as_boolean();
    if (b == nullptr) fail(key, std::string("expected true or false, got ") + type_name(*n));
    return b->get();
  }
  std::optional<std::string> string(std::string_view key) {
    const toml::node* n = node(key);
    if (n == nullptr) return std::nullopt;
    const auto* s = n->as_string();
    if (s == nullptr) fail(key, std::string("expected a string, got ") + type_name(*n));
    return s->get();
  }
  /// A string from a fixed set of names; the message lists them.
  std::optional<std::string> choice(std::string_view key, const std::vector<std::string>& allowed) {
    auto s = string(key);
    if (!s) return s;
    for (const std::string& a : allowed) {
      if (a == *s) return s;
    }
    std::string list;
    for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
    fail(key, "unknown value \"" + *s + "\" (one of: " + list + ")");
  }
  const toml::table* subtable(std::string_view key) {
    const toml::node* n = node(key);
    if (n == nullptr) return nullptr;
    const auto* t = n->as_table();
    if (t == nullptr) fail(key, std::string("expected a table, got ") + type_name(*n));
    return t;
  }
  const toml::array* array(std::string_view key) {
    const toml::node* n = node(key);
    if (n == nullptr) return nullptr;
    const auto* a = n->as_array();
    if (a == nullptr) fail(key, std::string("expected an array, got ") + type_name(*n));
    return a;
  }
  /// An array of exactly count numbers in [lo, hi].
  template <std::size_t N>
  void vec(std::string_view key, std::array<double, N>& out, double lo, double hi) {
    const toml::array* a = array(key);
    if (a == nullptr) return;
    if (a->size() != N) fail(key, "expected " + std::to_string(N) + " numbers, got " + std::to_string(a->size()));
    for (std::size_t i = 0; i < N; ++i) {
      out[i] = number_of(*a->get(i), full(key) + "[" + std::to_string(i) + "]", lo, hi);
    }
  }
  /// Every key present must have been read.
  void finish() const {
    for (const auto& [k, v] : t_) {
      if (used_.count(std::string(k.str())) == 0) {
        fail_at(k.source(), full(k.str()), "unknown key" +
                                               (prefix_.empty() ? std::string() : " in [" + prefix_ + "]"));
      }
    }
  }
  [[nodiscard]] const std::string& file() const { return file_; }

  static const char* type_name(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::table: return "a table";
      case toml::node_type::array: return "an array";
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a float";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::date: return "a date";
      case toml::node_type::time: return "a time";
      case toml::node_type::date_time: return "a date-time";
      case toml::node_type::none: break;
    }
    return "nothing";
  }

 private:
  const toml::table& t_;
  std::string prefix_;
  const std::string& file_;
  std::set<std::string> used_;
};

/// Calls f(reader) for each element of an array of tables (key[i]).
void each_table(Reader& parent, std::string_view key, std::size_t max_count,
                const std::function<void(Reader&, std::size_t)>& f) {
  const toml::array* a = parent.array(key);
  if (a == nullptr) return;
  if (a->size() > max_count) {
    parent.fail(key, "at most " + std::to_string(max_count) + " entries, got " + std::to_string(a->size()));
  }
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& n = *a->get(i);
    const std::string name = parent.full(key) + "[" + std::to_string(i) + "]";
    const auto* t = n.as_table();
    if (t == nullptr) parent.fail_at(n.source(), name, std::string("expected a table, got ") + Reader::type_name(n));
    Reader r(*t, name, parent.file());
    f(r, i);
    r.finish();
  }
}

std::vector<std::string> paper_trajectory_names() {
  std::vector<std::string> v;
  for (trajectory::Kind k : trajectory::kAllKinds) v.emplace_back(trajectory::name(k));
  return v;
}

constexpr double kMaxTime_s = 3600.0;
constexpr double kMaxPos_m = 1.0e4;

/// The seven keys [vehicle] (control::VehicleParams) and [plant] (sitl::Airframe) share, with
/// their ranges: the two structs use the same field names.
template <class Frame>
void read_airframe(Reader& r, Frame& a) {
  r.set("mass_kg", a.mass_kg, 0.01, 1000.0);
  r.set("arm_m", a.arm_m, 0.01, 10.0);
  r.set("thrust_coeff_Ns2", a.thrust_coeff_Ns2, 1e-9, 1.0);
  r.set("drag_coeff_Nms2", a.drag_coeff_Nms2, 1e-12, 1.0);
  r.set("ixx_kgm2", a.ixx_kgm2, 1e-6, 1000.0);
  r.set("iyy_kgm2", a.iyy_kgm2, 1e-6, 1000.0);
  r.set("izz_kgm2", a.izz_kgm2, 1e-6, 1000.0);
}

void read_vehicle(Reader& r, control::VehicleParams& v) {
  read_airframe(r, v);
  r.set("omega_max_radps", v.omega_max_radps, 1.0, 1e5);
}

// The true airframe, where it differs from [vehicle]: absolute values, or factors on the
// believed vehicle's (mass_scale ...), as windhover-sim's --plant-*-scale flags; not both.
void read_plant(Reader& r, sitl::Airframe& a) {
  read_airframe(r, a);
  r.set("esc_full_scale_radps", a.esc.full_scale_radps, 1.0, 1e5);
  sitl::AirframeScale k;
  const auto factor = [&](const char* key, std::initializer_list<const char*> absolute, double& v) {
    if (auto x = r.number(key, 0.05, 20.0)) {
      for (const char* abs_key : absolute) {
        if (r.has(abs_key)) r.fail(key, std::string("give either ") + key + " or " + abs_key + ", not both");
      }
      v = *x;
    }
  };
  factor("mass_scale", {"mass_kg"}, k.mass);
  factor("inertia_scale", {"ixx_kgm2", "iyy_kgm2", "izz_kgm2"}, k.inertia);
  factor("thrust_scale", {"thrust_coeff_Ns2"}, k.thrust);
  factor("drag_scale", {"drag_coeff_Nms2"}, k.drag);
  factor("arm_scale", {"arm_m"}, k.arm);
  a = sitl::scaled(a, k);
}

void read_trajectory(Reader& r, trajectory::Path& p) {
  std::vector<std::string> kinds = paper_trajectory_names();
  kinds.emplace_back("waypoints");
  kinds.emplace_back("polynomial");
  r.require("kind");
  const std::string kind = *r.choice("kind", kinds);
  if (kind == "waypoints") {
    p = trajectory::Path{trajectory::Kind::kWaypoints};
    if (auto i = r.choice("interpolation", {"linear", "cubic"})) {
      p.interpolation = *i == "linear" ? trajectory::Interpolation::kLinear : trajectory::Interpolation::kCubic;
    }
    r.require("waypoints");
    double last_t = -1.0;
    each_table(r, "waypoints", trajectory::kMaxWaypoints, [&](Reader& w, std::size_t i) {
      w.require("t_s");
      w.require("pos_m");
      trajectory::Waypoint wp;
      wp.t_s = *w.number("t_s", 0.0, kMaxTime_s);
      if (!(wp.t_s > last_t)) w.fail("t_s", "waypoint times must increase (previous " + fmt_num(last_t) + ")");
      last_t = wp.t_s;
      w.vec("pos_m", wp.pos_m, -kMaxPos_m, kMaxPos_m);
      p.waypoints[i] = wp;
      p.waypoint_count = static_cast<std::uint8_t>(i + 1);
    });
    if (p.waypoint_count < 2) r.fail("waypoints", "at least 2 waypoints");
  } else if (kind == "polynomial") {
    p = trajectory::Path{trajectory::Kind::kPolynomial};
    r.require("segments");
    each_table(r, "segments", trajectory::kMaxSegments, [&](Reader& s, std::size_t i) {
      s.require("duration_s");
      trajectory::Segment seg;
      seg.duration_s = *s.number("duration_s", 1e-3, kMaxTime_s);
      const char* axes[3] = {"x", "y", "z"};
      for (std::size_t k = 0; k < 3; ++k) {
        s.require(axes[k]);
        const toml::array* a = s.array(axes[k]);
        if (a->empty() || a->size() > trajectory::kPolyCoefficients) {
          s.fail(axes[k], "expected 1 to " + std::to_string(trajectory::kPolyCoefficients) +
                              " coefficients (c0, c1 tau, ...), got " + std::to_string(a->size()));
        }
        for (std::size_t c = 0; c < a->size(); ++c) {
          seg.coeff[k][c] = s.number_of(*a->get(c), s.full(axes[k]) + "[" + std::to_string(c) + "]", -1e6, 1e6);
        }
      }
      p.segments[i] = seg;
      p.segment_count = static_cast<std::uint8_t>(i + 1);
    });
    if (p.segment_count < 1) r.fail("segments", "at least 1 segment");
  } else {
    p = trajectory::Path{*trajectory::from_name(kind)};
  }
}

/// [[SECTION.breakpoints]]: { t_s = ..., VALUE_KEY = ... } entries, times strictly increasing.
template <class Breakpoint, std::size_t N>
void read_breakpoints(Reader& r, const char* value_key, double Breakpoint::*value, double lo, double hi,
                      std::array<Breakpoint, N>& out, std::uint8_t& count) {
  double last_t = -1.0;
  each_table(r, "breakpoints", N, [&](Reader& b, std::size_t i) {
    b.require("t_s");
    b.require(value_key);
    Breakpoint bp;
    bp.t_s = *b.number("t_s", 0.0, kMaxTime_s);
    if (!(bp.t_s > last_t)) b.fail("t_s", "breakpoint times must increase (previous " + fmt_num(last_t) + ")");
    last_t = bp.t_s;
    bp.*value = *b.number(value_key, lo, hi);
    out[i] = bp;
    count = static_cast<std::uint8_t>(i + 1);
  });
}

void read_payload(Reader& r, sitl::PayloadParams& p) {
  r.require("profile");
  p = sitl::PayloadParams{
      *sitl::payload_from_name(*r.choice("profile", names_of(sitl::kPayloadProfiles)))};
  r.set("onset_s", p.onset_s, 0.0, kMaxTime_s);
  r.set("added_ratio", p.added_ratio, -1.0, 100.0);
  if (r.has("added_ratio") && r.has("added_kg")) r.fail("added_kg", "give added_kg or added_ratio, not both");
  if (auto v = r.number("added_kg", -1000.0, 1000.0)) p.added_kg = *v;
  r.set("sine_mean_ratio", p.sine_mean_ratio, -1.0, 100.0);
  r.set("sine_amplitude_ratio", p.sine_amplitude_ratio, 0.0, 100.0);
  r.set("sine_period_s", p.sine_period_s, 0.01, kMaxTime_s);
  r.set("ramp_s", p.ramp_s, 0.01, kMaxTime_s);
  r.set("drop_s", p.drop_s, 0.0, kMaxTime_s);
  read_breakpoints(r, "added_kg", &sitl::MassBreakpoint::added_kg, -1000.0, 1000.0, p.breakpoints,
                   p.breakpoint_count);
  if (p.profile == sitl::PayloadProfile::kBreakpoints && p.breakpoint_count == 0) r.require("breakpoints");
}

void read_wind(Reader& r, sitl::WindParams& w) {
  r.require("profile");
  w = sitl::WindParams{
      *sitl::wind_from_name(*r.choice("profile", names_of(sitl::kWindProfiles)))};
  // The paper's profiles carry its 10 dB noise; the user profiles start noise-free.
  w.noise = w.profile == sitl::WindProfile::kStep || w.profile == sitl::WindProfile::kSine;
  r.set("onset_s", w.onset_s, 0.0, kMaxTime_s);
  r.set("v20_mps", w.v20_mps, -100.0, 100.0);
  r.set("sine_amplitude_mps", w.sine_amplitude_mps, 0.0, 100.0);
  r.set("sine_period_s", w.sine_period_s, 0.01, kMaxTime_s);
  r.set("snr_db", w.snr_db, -40.0, 100.0);
  if (auto v = r.number("noise_sigma_mps", 0.0, 100.0)) w.noise_sigma_mps = *v;
  if (r.has("snr_db") && r.has("noise_sigma_mps")) r.fail("noise_sigma_mps", "give snr_db or noise_sigma_mps, not both");
  if (auto b = r.boolean("noise")) w.noise = *b;
  r.set("steady_mps", w.steady_mps, -100.0, 100.0);
  r.set("log_c_m", w.log_c, 0.001, 19.0);
  r.set("rho_air_kgpm3", w.rho_air_kgpm3, 0.0, 10.0);
  r.set("cd", w.cd, 0.0, 10.0);
  r.vec("area_m2", w.area_m2, 0.0, 100.0);
  each_table(r, "gusts", sitl::kMaxGusts, [&](Reader& g, std::size_t i) {
    g.require("start_s");
    g.require("duration_s");
    g.require("amplitude_mps");
    sitl::Gust gust;
    gust.start_s = *g.number("start_s", 0.0, kMaxTime_s);
    gust.duration_s = *g.number("duration_s", 0.01, kMaxTime_s);
    gust.amplitude_mps = *g.number("amplitude_mps", -100.0, 100.0);
    w.gusts[i] = gust;
    w.gust_count = static_cast<std::uint8_t>(i + 1);
  });
  if (w.profile == sitl::WindProfile::kGusts && w.gust_count == 0) r.require("gusts");
  read_breakpoints(r, "v20_mps", &sitl::WindBreakpoint::v20_mps, -100.0, 100.0, w.breakpoints,
                   w.breakpoint_count);
  if (w.profile == sitl::WindProfile::kBreakpoints && w.breakpoint_count == 0) r.require("breakpoints");
}

void read_gains(Reader& r, control::CascadeGains& g) {
  const std::pair<const char*, control::PidGains*> loops[] = {
      {"x", &g.x}, {"y", &g.y}, {"z", &g.z}, {"roll", &g.roll}, {"pitch", &g.pitch}, {"yaw", &g.yaw}};
  for (const auto& [key, pid] : loops) {
    const toml::table* t = r.subtable(key);
    if (t == nullptr) continue;
    Reader l(*t, r.full(key), r.file());
    l.set("kp", pid->kp, 0.0, 1e4);
    l.set("kd", pid->kd, 0.0, 1e4);
    l.set("ki", pid->ki, 0.0, 1e4);
    l.finish();
  }
}

void read_estimator(Reader& r, Scenario& sc) {
  if (auto m = r.choice("mode", names_of(estimation::kModeNames))) sc.estimator = *estimation::mode_from_name(*m);
  EstimatorSettings& e = sc.estimator_settings;
  if (auto v = r.number("mass_min_kg", 0.0, 1000.0)) e.mass_min_kg = v;
  if (auto v = r.number("mass_max_kg", 0.001, 1000.0)) e.mass_max_kg = v;
  if (auto v = r.number("mass_step_kg", 0.0, 1000.0)) e.mass_step_kg = v;
  if (auto v = r.number("dist_max_mps2", 0.0, 1000.0)) e.dist_max_mps2 = v;
  if (auto v = r.number("dist_step_mps2", 0.0, 1000.0)) e.dist_step_mps2 = v;
  if (auto v = r.integer("collect_ticks", 1, 100000)) e.collect_ticks = static_cast<int>(*v);
  if (auto v = r.integer("batch_units_per_tick", 1, 1000)) e.batch_units_per_tick = static_cast<int>(*v);
  if (auto v = r.integer("batch_rows", 1, 50)) e.batch_rows = static_cast<int>(*v);
  if (auto v = r.integer("batch_trial_rows", 1, 50)) e.batch_trial_rows = static_cast<int>(*v);
  if (auto v = r.integer("batch_factor_macs", 1, 10000000)) e.batch_factor_macs = static_cast<int>(*v);
  if (auto v = r.integer("batch_tick_budget", 1, 100000000)) e.batch_tick_budget = static_cast<long>(*v);
  if (auto v = r.integer("online_trials_per_tick", 1, 100)) e.online_trials_per_tick = static_cast<int>(*v);
  if (auto v = r.boolean("mass_handover")) e.mass_handover = *v;
  if (auto b = r.choice("bootstrap", names_of(estimation::kBootstrapNames))) {
    e.bootstrap = *estimation::bootstrap_from_name(*b);
  }
  if (auto s = r.choice("schedule", names_of(estimation::kScheduleNames))) {
    e.schedule = *estimation::schedule_from_name(*s);
  }
  // Packing needs the fine cut's units: the schedule's own, or the file's.
  const nn::BatchSchedule base = estimation::schedule_info(e.schedule.value_or(estimation::kDefaultSchedule.schedule)).batch;
  const bool units = e.batch_rows.value_or(base.accumulate_rows) > 0 && e.batch_trial_rows.value_or(base.trial_rows) > 0 &&
                     e.batch_factor_macs.value_or(base.factor_macs) > 0;
  if (e.batch_tick_budget && !units) {
    r.fail("batch_tick_budget", "needs batch_rows, batch_trial_rows and batch_factor_macs (the units it packs; the coarse schedule has none)");
  }
  if (e.mass_min_kg && e.mass_max_kg && *e.mass_min_kg > *e.mass_max_kg) {
    r.fail("mass_min_kg", "must not exceed mass_max_kg");
  }
}

void read_campaign(Reader& r, CampaignSpec& c) {
  if (const toml::array* a = r.array("trajectories")) {
    const std::vector<std::string> names = paper_trajectory_names();
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node& n = *a->get(i);
      const std::string key = r.full("trajectories") + "[" + std::to_string(i) + "]";
      const auto* s = n.as_string();
      if (s == nullptr) r.fail_at(n.source(), key, "expected a trajectory name");
      const auto k = trajectory::from_name(s->get());
      if (!k) r.fail_at(n.source(), key, "unknown trajectory \"" + s->get() + "\"");
      c.trajectories.emplace_back(*k);
    }
  }
  if (const toml::array* a = r.array("estimators")) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node& n = *a->get(i);
      const std::string key = r.full("estimators") + "[" + std::to_string(i) + "]";
      const auto* s = n.as_string();
      const auto m = s != nullptr ? estimation::mode_from_name(s->get()) : std::nullopt;
      if (!m) r.fail_at(n.source(), key, "expected one of nominal, neuro, dob, rls, oracle");
      c.estimators.push_back(*m);
    }
  }
  if (auto v = r.integer("seeds", 1, 100000)) c.seeds = static_cast<unsigned>(*v);
  if (auto p = r.choice("paper", {"payload-step", "wind-step"})) c.paper = *p;
  if (auto s = r.string("mse_table")) c.mse_table = *s;
  if (auto s = r.string("max_table")) c.max_table = *s;
}

/// [sensors] profile and the [sensors.imu] / .gnss / .mocap / .baro / .mag overrides of its
/// models (sitl/sensors/sensor_params.hpp; docs/scenario-format.md). Overrides apply on top of
/// the profile's defaults; `enabled` adds or removes a sensor.
void read_sensor_models(Reader& r, sitl::SensorSuiteParams& out) {
  std::vector<std::string> names;
  for (const sitl::SensorProfileName& p : sitl::kSensorProfiles) names.emplace_back(p.name);
  const auto profile = r.choice("profile", names);
  out = sitl::sensor_profile_params(profile ? *sitl::sensor_profile_from_name(*profile) : sitl::SensorProfile::kIdeal);
  const auto sub = [&](const char* key, const auto& read) {
    if (const toml::table* t = r.subtable(key)) {
      Reader v(*t, r.full(key), r.file());
      if (out.profile == sitl::SensorProfile::kIdeal) {
        v.fail_at(t->source(), r.full(key), "the ideal profile has no sensor models: set profile = \"mocap\" or \"gnss\"");
      }
      read(v);
      v.finish();
    }
  };
  constexpr double kMaxLatency_s = 1.0;
  sub("imu", [&](Reader& v) {
    sitl::ImuParams& p = out.imu;
    if (auto b = v.boolean("enabled")) p.enabled = *b;
    v.set("gyro_noise_density_radps_rthz", p.gyro_noise_density_radps_rthz, 0.0, 1.0);
    v.set("gyro_random_walk_radps2_rthz", p.gyro_random_walk_radps2_rthz, 0.0, 1.0);
    v.set("gyro_turn_on_bias_radps", p.gyro_turn_on_bias_radps, 0.0, 1.0);
    v.set("accel_noise_density_mps2_rthz", p.accel_noise_density_mps2_rthz, 0.0, 10.0);
    v.set("accel_random_walk_mps3_rthz", p.accel_random_walk_mps3_rthz, 0.0, 10.0);
    v.set("accel_turn_on_bias_mps2", p.accel_turn_on_bias_mps2, 0.0, 10.0);
    v.vec("gyro_scale_error", p.gyro_scale_error, -0.5, 0.5);
    v.vec("accel_scale_error", p.accel_scale_error, -0.5, 0.5);
    v.set("latency_s", p.latency_s, 0.0, 0.15);
  });
  sub("gnss", [&](Reader& v) {
    sitl::GnssParams& p = out.gnss;
    if (auto b = v.boolean("enabled")) p.enabled = *b;
    v.set("rate_hz", p.rate_hz, 5.0, 10.0);
    v.set("latency_s", p.latency_s, 0.0, kMaxLatency_s);
    v.set("pos_noise_h_m", p.pos_noise_h_m, 0.0, 100.0);
    v.set("pos_noise_v_m", p.pos_noise_v_m, 0.0, 100.0);
    v.set("vel_noise_h_mps", p.vel_noise_h_mps, 0.0, 100.0);
    v.set("vel_noise_v_mps", p.vel_noise_v_mps, 0.0, 100.0);
    v.set("pos_bias_h_m", p.pos_bias_h_m, 0.0, 100.0);
    v.set("pos_bias_v_m", p.pos_bias_v_m, 0.0, 100.0);
    v.set("bias_correlation_s", p.bias_correlation_s, 0.01, 1.0e6);
    if (const toml::array* a = v.array("outages")) {
      if (a->size() > sitl::GnssParams::kMaxOutages) {
        v.fail("outages", "at most " + std::to_string(sitl::GnssParams::kMaxOutages) + " windows, got " +
                              std::to_string(a->size()));
      }
      p.outage_count = static_cast<std::uint8_t>(a->size());
      for (std::size_t i = 0; i < a->size(); ++i) {
        const toml::node& n = *a->get(i);
        const std::string key = v.full("outages") + "[" + std::to_string(i) + "]";
        const auto* w = n.as_array();
        if (w == nullptr || w->size() != 2) v.fail_at(n.source(), key, "expected [start_s, end_s]");
        const double start = v.number_of(*w->get(0), key + "[0]", 0.0, kMaxTime_s);
        const double end = v.number_of(*w->get(1), key + "[1]", 0.0, kMaxTime_s);
        if (!(end > start)) v.fail_at(n.source(), key, "the window ends before it starts");
        p.outages[i] = {start, end};
      }
    }
  });
  sub("mocap", [&](Reader& v) {
    sitl::MocapParams& p = out.mocap;
    if (auto b = v.boolean("enabled")) p.enabled = *b;
    v.set("rate_hz", p.rate_hz, 1.0, 100.0);
    v.set("latency_s", p.latency_s, 0.0, kMaxLatency_s);
    v.set("pos_noise_m", p.pos_noise_m, 0.0, 10.0);
    v.set("att_noise_rad", p.att_noise_rad, 0.0, 1.0);
  });
  sub("baro", [&](Reader& v) {
    sitl::BaroParams& p = out.baro;
    if (auto b = v.boolean("enabled")) p.enabled = *b;
    v.set("rate_hz", p.rate_hz, 1.0, 100.0);
    v.set("latency_s", p.latency_s, 0.0, kMaxLatency_s);
    v.set("noise_m", p.noise_m, 0.0, 100.0);
    v.set("drift_m", p.drift_m, 0.0, 100.0);
    v.set("drift_correlation_s", p.drift_correlation_s, 0.01, 1.0e6);
    v.set("ground_pressure_pa", p.ground_pressure_pa, 1.0e4, 1.2e5);
    v.set("temperature_k", p.temperature_k, 180.0, 340.0);
  });
  sub("mag", [&](Reader& v) {
    sitl::MagParams& p = out.mag;
    if (auto b = v.boolean("enabled")) p.enabled = *b;
    v.set("rate_hz", p.rate_hz, 1.0, 100.0);
    v.set("latency_s", p.latency_s, 0.0, kMaxLatency_s);
    v.set("field_gauss", p.field_gauss, 0.0, 10.0);
    v.set("inclination_deg", p.inclination_deg, -90.0, 90.0);
    v.set("declination_deg", p.declination_deg, -180.0, 180.0);
    v.set("noise_density_gauss_rthz", p.noise_density_gauss_rthz, 0.0, 1.0);
    v.vec("offset_gauss", p.offset_gauss, -10.0, 10.0);
  });
  // Rates and latencies live on the control period's grid (sitl/sensors/sensor_suite.hpp).
  if (const std::optional<const char*> bad = sitl::check_sensor_params(out, static_cast<double>(control::kTs_s))) {
    const std::string what = *bad;
    const std::size_t colon = what.find(':');
    const std::string key = what.substr(0, colon);
    const std::size_t dot = key.find('.');
    const toml::node* t = r.table().get(key.substr(0, dot));
    const toml::node* n = t != nullptr && t->as_table() != nullptr ? t->as_table()->get(key.substr(dot + 1)) : nullptr;
    r.fail_at(n != nullptr ? n->source() : r.table().source(), r.full(key), what.substr(colon + 2));
  }
}

ScenarioFile read_root(const toml::table& root, const std::string& file) {
  ScenarioFile out;
  out.path = file;
  out.name = std::filesystem::path(file).stem().string();
  Reader r(root, "", file);
  r.require("windhover_scenario");
  const std::int64_t version = *r.integer("windhover_scenario", 1, 1000);
  if (version != kScenarioFormatVersion) {
    r.fail("windhover_scenario", "format version " + std::to_string(version) + " is not supported (this build reads " +
                                     std::to_string(kScenarioFormatVersion) + ")");
  }
  if (auto s = r.string("name")) out.name = *s;
  if (auto s = r.string("description")) out.description = *s;
  Scenario& sc = out.scenario;
  r.set("duration_s", sc.duration_s, 0.01, kMaxTime_s);
  if (auto v = r.integer("seed", 0, std::numeric_limits<std::int64_t>::max())) sc.seed = static_cast<std::uint64_t>(*v);
  const std::optional<std::string> esc = r.choice("esc", {"reversible", "forward-only"});
  if (esc) sc.vehicle.reversible_rotors = *esc == "reversible";

  // Injected faults on the flight task's link (docs/faults.md), one SPEC string each; the
  // windows are in flight seconds and the draws are seeded by seed.
  if (const toml::array* a = r.array("faults")) {
    if (a->size() > 64) r.fail("faults", "at most 64 entries, got " + std::to_string(a->size()));
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node& n = *a->get(i);
      const std::string key = "faults[" + std::to_string(i) + "]";
      const auto* spec = n.as_string();
      if (spec == nullptr) r.fail_at(n.source(), key, std::string("expected a fault SPEC string, got ") + Reader::type_name(n));
      std::string error;
      const std::optional<sitl::FaultSpec> f = sitl::parse_fault_spec(spec->get(), error);
      if (!f) r.fail_at(n.source(), key, error);
      sc.faults.push_back(*f);
    }
  }

  // Each table is read by its own Reader, which refuses the keys it does not know.
  const auto table = [&](const char* name, const auto& read) {
    if (const toml::table* t = r.subtable(name)) {
      Reader v(*t, name, file);
      read(v);
      v.finish();
    }
  };
  table("vehicle", [&](Reader& v) { read_vehicle(v, sc.vehicle); });
  // The true plant is the believed vehicle unless [plant] says where it differs.
  sc.plant = airframe_of(sc.vehicle);
  table("plant", [&](Reader& v) { read_plant(v, sc.plant); });
  table("trajectory", [&](Reader& v) { read_trajectory(v, sc.trajectory); });
  table("payload", [&](Reader& v) { read_payload(v, sc.payload); });
  table("wind", [&](Reader& v) { read_wind(v, sc.wind); });
  table("gains", [&](Reader& v) { read_gains(v, sc.gains); });
  table("sensors", [&](Reader& v) {
    sitl::SensorNoise& n = sc.sensor_noise;
    v.set("pos_sigma_m", n.pos_m, 0.0, 100.0);
    v.set("vel_sigma_mps", n.vel_mps, 0.0, 100.0);
    v.set("acc_sigma_mps2", n.acc_mps2, 0.0, 100.0);
    v.set("att_sigma_rad", n.att_rad, 0.0, 1.0);
    v.set("rate_sigma_radps", n.rate_radps, 0.0, 10.0);
    read_sensor_models(v, sc.sensors);
  });
  table("estimator", [&](Reader& v) { read_estimator(v, sc); });
  table("campaign", [&](Reader& v) { read_campaign(v, out.campaign); });
  // A sensor model's fault needs its sensor; freeze and sensor-bias the snapshot frames.
  if (const std::string why = sitl::sensor_fault_refusal(sc.faults, sc.sensors); !why.empty()) r.fail("faults", why);
  r.finish();
  return out;
}

}  // namespace

ScenarioFile parse_scenario_text(std::string_view text, const std::string& source) {
  // toml++ parses nested arrays, inline tables and dotted keys recursively: tens of thousands
  // of levels would overflow the stack before it could say the file is wrong.
  if (std::string nesting; !check_toml_nesting(text, kMaxTomlDepth, kMaxTomlDottedKeys, nesting)) {
    throw ScenarioFileError(source + ":" + nesting);
  }
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << source << ":" << e.source().begin.line << ":" << e.source().begin.column
      << ": malformed TOML: " << e.description();
    throw ScenarioFileError(s.str());
  }
  return read_root(root, source);
}

ScenarioFile load_scenario_file(const std::string& path) {
  std::string text;
  std::string error;
  if (!read_input_file(path, InputKind::kScenario, text, error)) throw ScenarioFileError(error);
  return parse_scenario_text(text, path);
}

}  // namespace windhover::tools
