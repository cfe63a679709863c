#include "firmware/image/image_config.hpp"

#include <cstring>

#include "hal/hex.hpp"

namespace windhover::board {

namespace {

bool parse_decimal(std::string_view s, std::uint64_t& out) noexcept {
  if (s.empty() || s.size() > 19) return false;
  std::uint64_t v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10u + static_cast<std::uint64_t>(c - '0');
  }
  out = v;
  return true;
}

bool parse_double_bits(std::string_view s, double& out) noexcept {
  std::uint64_t bits = 0;
  if (s.size() != 16 || !hal::parse_hex(s, bits)) return false;
  double v = 0.0;
  std::memcpy(&v, &bits, sizeof v);
  out = v;
  return true;
}

}  // namespace

ConfigStatus apply_config_token(std::string_view token, app::FlightConfig& cfg) noexcept {
  const std::size_t eq = token.find('=');
  if (eq == std::string_view::npos) return ConfigStatus::kUnknownKey;
  // (string_view's substr may throw; these bounds are checked)
  const std::string_view key(token.data(), eq);
  const std::string_view value(token.data() + eq + 1, token.size() - eq - 1);
  if (key == "trajectory") {
    const auto k = trajectory::from_name(value);
    if (!k) return ConfigStatus::kBadValue;
    cfg.trajectory = *k;
    return ConfigStatus::kOk;
  }
  if (key == "estimator") {
    const auto m = estimation::mode_from_name(value);
    if (!m) return ConfigStatus::kBadValue;
    cfg.estimator = *m;
    return ConfigStatus::kOk;
  }
  if (key == "seed") {
    std::uint64_t s = 0;
    if (!parse_decimal(value, s)) return ConfigStatus::kBadValue;
    cfg.estimators.seed = s;
    return ConfigStatus::kOk;
  }
  if (key == "reversible") {
    if (value != "0" && value != "1") return ConfigStatus::kBadValue;
    cfg.vehicle.reversible_rotors = value == "1";
    return ConfigStatus::kOk;
  }
  if (key == "mass_handover") {
    if (value != "0" && value != "1") return ConfigStatus::kBadValue;
    cfg.mass_handover = value == "1";
    return ConfigStatus::kOk;
  }
  if (key == "bootstrap") {
    const auto b = estimation::bootstrap_from_name(value);
    if (!b) return ConfigStatus::kBadValue;
    cfg.estimators.bootstrap = *b;
    return ConfigStatus::kOk;
  }
  if (key == "schedule") {
    const auto s = estimation::schedule_from_name(value);
    if (!s) return ConfigStatus::kBadValue;
    estimation::apply_schedule(cfg.estimators, *s);
    return ConfigStatus::kOk;
  }
  for (const ScheduleField& f : kScheduleFields) {
    if (key != f.key) continue;
    std::uint64_t v = 0;
    if (!parse_decimal(value, v) || v > f.max) return ConfigStatus::kBadValue;
    estimation::BankConfig& b = cfg.estimators;
    switch (f.field) {
      case ScheduleField::kUnits: b.batch_units_per_tick = static_cast<int>(v); break;
      case ScheduleField::kRows: b.batch_schedule.accumulate_rows = static_cast<int>(v); break;
      case ScheduleField::kTrialRows: b.batch_schedule.trial_rows = static_cast<int>(v); break;
      case ScheduleField::kFactorMacs: b.batch_schedule.factor_macs = static_cast<int>(v); break;
      case ScheduleField::kTickBudget: b.batch_schedule.tick_budget = static_cast<long>(v); break;
      case ScheduleField::kOnlineTrials: b.online_trials_per_tick = static_cast<int>(v); break;
    }
    return ConfigStatus::kOk;
  }
  for (const VehicleField& f : kVehicleFields) {
    if (key != f.key) continue;
    double v = 0.0;
    if (!parse_double_bits(value, v)) return ConfigStatus::kBadValue;
    cfg.vehicle.*f.member = static_cast<Real>(v);
    return ConfigStatus::kOk;
  }
  if (key == "nav") {
    if (value != "0" && value != "1") return ConfigStatus::kBadValue;
    cfg.nav.enabled = value == "1";
    return ConfigStatus::kOk;
  }
  if (key == "nav_horizon") {
    std::uint64_t v = 0;
    if (!parse_decimal(value, v) || v > 32u) return ConfigStatus::kBadValue;  // nav::kMaxHorizonPeriods
    cfg.nav.horizon_periods = static_cast<int>(v);
    return ConfigStatus::kOk;
  }
  for (const NavField& f : kNavFields) {
    if (key != f.key) continue;
    double v = 0.0;
    if (!parse_double_bits(value, v)) return ConfigStatus::kBadValue;
    set_nav_field(cfg.nav, f.slot, v);
    return ConfigStatus::kOk;
  }
  return ConfigStatus::kUnknownKey;
}

namespace {
Real* nav_real(app::NavConfig& n, std::uint8_t slot) noexcept {
  if (slot < 3) return &n.init_pos_m[slot];
  if (slot < 6) return &n.init_att_rad[slot - 3u];
  if (slot < 9) return &n.earth_field_gauss[slot - 6u];
  switch (slot) {
    case 9: return &n.baro_reference_pa;
    case 10: return &n.baro_reference_k;
    case 11: return &n.init_pos_sigma_m;
    case 12: return &n.init_vel_sigma_mps;
    case 13: return &n.init_att_sigma_rad;
    default: return nullptr;
  }
}
double* nav_origin(app::NavConfig& n, std::uint8_t slot) noexcept {
  switch (slot) {
    case 14: return &n.origin.latitude_deg;
    case 15: return &n.origin.longitude_deg;
    case 16: return &n.origin.height_m;
    default: return nullptr;
  }
}
}  // namespace

double nav_field(const app::NavConfig& n, std::uint8_t slot) noexcept {
  app::NavConfig c = n;
  if (const Real* r = nav_real(c, slot)) return static_cast<double>(*r);
  if (const double* d = nav_origin(c, slot)) return *d;
  return 0.0;
}

void set_nav_field(app::NavConfig& n, std::uint8_t slot, double v) noexcept {
  if (Real* r = nav_real(n, slot)) *r = static_cast<Real>(v);
  if (double* d = nav_origin(n, slot)) *d = v;
}

ConfigStatus apply_command_line(std::string_view line, app::FlightConfig& cfg,
                                std::string_view& bad_token) noexcept {
  ImageOptions ignored;
  return apply_command_line(line, cfg, ignored, bad_token);
}

ConfigStatus apply_command_line(std::string_view line, app::FlightConfig& cfg, ImageOptions& image,
                                std::string_view& bad_token) noexcept {
  constexpr std::string_view kTimerPeriod = "timer_period_us=";
  bool first = true;
  while (!line.empty()) {
    const std::size_t start = line.find_first_not_of(' ');
    if (start == std::string_view::npos) break;
    line.remove_prefix(start);
    const std::size_t end = line.find(' ');
    const std::string_view token(line.data(), end == std::string_view::npos ? line.size() : end);
    line.remove_prefix(end == std::string_view::npos ? line.size() : end);
    if (first) {
      first = false;  // the program name
      continue;
    }
    ConfigStatus st = ConfigStatus::kOk;
    // (no compare(pos, ...) or substr: they may throw; the length is checked first)
    if (token.size() >= kTimerPeriod.size() && std::string_view(token.data(), kTimerPeriod.size()) == kTimerPeriod) {
      std::uint64_t v = 0;
      const std::string_view value(token.data() + kTimerPeriod.size(), token.size() - kTimerPeriod.size());
      if (parse_decimal(value, v) && v >= 1000u && v <= 1'000'000u) {
        image.timer_period_us = static_cast<std::uint32_t>(v);
      } else {
        st = ConfigStatus::kBadValue;
      }
    } else {
      st = apply_config_token(token, cfg);
    }
    if (st != ConfigStatus::kOk) {
      bad_token = token;
      return st;
    }
  }
  return ConfigStatus::kOk;
}

}  // namespace windhover::board
