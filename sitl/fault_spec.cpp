#include "sitl/fault_spec.hpp"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstdio>

#include "firmware/can/signal_table.hpp"

namespace windhover::sitl {
namespace {

// The measured signals in snapshot order: A and B of 0x100..0x106, then A of 0x107 (the tick is
// not a measurement).
constexpr std::array<std::string_view, kSensorSignalCount> kSignalNames = [] {
  std::array<std::string_view, kSensorSignalCount> n{};
  std::size_t k = 0;
  for (std::size_t i = 0; i < can::kSensorFrameCount; ++i) {
    n[k++] = can::kFrameSpecs[i].a.name;
    if (k < kSensorSignalCount) n[k++] = can::kFrameSpecs[i].b.name;
  }
  return n;
}();

bool parse_number(std::string_view text, double& out) {
  if (text.empty() || text.size() > 64) return false;
  const char c0 = text.front();
  if (!(c0 == '-' || c0 == '+' || c0 == '.' || (c0 >= '0' && c0 <= '9'))) return false;
  const std::string s(text);
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) return false;
  out = v;
  return true;
}

std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

// The registry of fault kinds: what the parser accepts and what the help texts and errors list.
struct KindName {
  FaultKind kind;
  std::string_view name;
  int args;                 // ':'-separated arguments after the name
  std::string_view syntax;  // as the grammar lists it
};
constexpr std::array<KindName, 14> kKinds{{
    {FaultKind::kDrop, "drop", 1, "drop:P"},
    {FaultKind::kBurst, "burst", 0, "burst"},
    {FaultKind::kDelay, "delay", 1, "delay:MS"},
    {FaultKind::kDuplicate, "duplicate", 1, "duplicate:P"},
    {FaultKind::kReorder, "reorder", 1, "reorder:P"},
    {FaultKind::kBitflip, "bitflip", 1, "bitflip:P"},
    {FaultKind::kFreeze, "freeze", 0, "freeze"},
    {FaultKind::kEscLink, "esc-link", 0, "esc-link"},
    {FaultKind::kSensorBias, "sensor-bias", 2, "sensor-bias:SIGNAL:VALUE"},
    {FaultKind::kGnssOutage, "gnss-outage", 0, "gnss-outage"},
    {FaultKind::kImuBiasJump, "imu-bias-jump", 2, "imu-bias-jump:AXIS:VALUE"},
    {FaultKind::kGyroStuck, "gyro-stuck", 1, "gyro-stuck:AXIS"},
    {FaultKind::kBaroStep, "baro-step", 1, "baro-step:METRES"},
    {FaultKind::kMagInterference, "mag-interference", 1, "mag-interference:GAUSS"},
}};

// imu-bias-jump's axes (gyroscope rad/s, accelerometer m/s^2), gyro-stuck's the first three
// without the 'g'.
constexpr std::array<std::string_view, kImuAxisCount> kImuAxes{"gx", "gy", "gz", "ax", "ay", "az"};
constexpr std::array<std::string_view, 3> kBodyAxes{"x", "y", "z"};

// Magnitudes beyond which a sensor fault is no longer a sensor's (a typo, most likely).
constexpr double kMaxGyroJump_radps = 10.0;
constexpr double kMaxAccelJump_mps2 = 100.0;
constexpr double kMaxBaroStep_m = 1000.0;
constexpr double kMaxMagField_gauss = 10.0;

// The sensor each sensor model fault needs, for sensor_fault_refusal.
struct SensorNeed {
  FaultKind kind;
  std::string_view sensor;
  std::string_view profiles;  // that have it
};
constexpr std::array<SensorNeed, 5> kNeeds{{
    {FaultKind::kGnssOutage, "a GNSS receiver", "gnss"},
    {FaultKind::kImuBiasJump, "an IMU", "mocap, gnss"},
    {FaultKind::kGyroStuck, "an IMU", "mocap, gnss"},
    {FaultKind::kBaroStep, "a barometer", "gnss"},
    {FaultKind::kMagInterference, "a magnetometer", "gnss"},
}};

bool has_sensor(FaultKind k, const SensorSuiteParams& s) {
  switch (k) {
    case FaultKind::kGnssOutage: return s.gnss.enabled;
    case FaultKind::kImuBiasJump:
    case FaultKind::kGyroStuck: return s.imu.enabled;
    case FaultKind::kBaroStep: return s.baro.enabled;
    case FaultKind::kMagInterference: return s.mag.enabled;
    default: return true;
  }
}

// The shortest %g text that reads back as v.
std::string fmt(double v) {
  char buf[64];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

}  // namespace

std::string fault_kinds_syntax() {
  std::string out;
  for (const KindName& k : kKinds) {
    if (!out.empty()) out += ", ";
    out += k.syntax;
  }
  return out;
}

std::string_view imu_axis_name(std::size_t index) noexcept {
  return index < kImuAxisCount ? kImuAxes[index] : std::string_view{};
}

std::string sensor_fault_refusal(const std::vector<FaultSpec>& specs, const SensorSuiteParams& sensors) {
  const std::string profile = "sensor profile \"" + std::string(name(sensors.profile)) + "\"";
  std::size_t model_faults = 0;
  for (const FaultSpec& f : specs) {
    const std::string what = "fault '" + to_string(f) + "'";
    if (is_sensor_model_fault(f.kind)) {
      ++model_faults;
      if (has_sensor(f.kind, sensors)) continue;
      for (const SensorNeed& n : kNeeds) {
        if (n.kind == f.kind) {
          return what + " acts on " + std::string(n.sensor) + ", which " + profile +
                 " does not have (profiles with one: " + std::string(n.profiles) + ", --sensors PROFILE)";
        }
      }
    }
    if ((f.kind == FaultKind::kFreeze || f.kind == FaultKind::kSensorBias) && sensors.any()) {
      return what + " acts on the perfect-state snapshot frames 0x100..0x107, which " + profile +
             " does not send (its sensors' faults: gnss-outage, imu-bias-jump, gyro-stuck, baro-step, "
             "mag-interference)";
    }
  }
  if (model_faults > kMaxSensorFaults) {
    return std::to_string(model_faults) + " faults of the sensor models, at most " +
           std::to_string(kMaxSensorFaults) + " in one flight";
  }
  return {};
}

std::string_view sensor_signal_name(std::size_t index) noexcept {
  return index < kSensorSignalCount ? kSignalNames[index] : std::string_view{};
}

std::optional<FaultSpec> parse_fault_spec(std::string_view spec, std::string& error) {
  const std::string_view whole = spec;
  const KindName* kind = nullptr;
  // The kind's own syntax once it is known, else the kinds' names (one line stays short: the
  // whole syntax of every kind is --help's).
  auto fail = [&](const std::string& why) -> std::optional<FaultSpec> {
    std::string names;
    for (const KindName& k : kKinds) names += (names.empty() ? "" : ", ") + std::string(k.name);
    error = "bad fault " + quoted(whole) + ": " + why +
            (kind != nullptr ? " (" + std::string(kind->syntax) + ", optionally @START-END in seconds)"
                             : " (one of " + names + "; each optionally @START-END in seconds, syntax in --help)");
    return std::nullopt;
  };
  if (spec.empty()) return fail("empty");
  FaultSpec f;
  const std::size_t at = spec.find('@');
  if (at != std::string_view::npos) {
    const std::string_view win = spec.substr(at + 1);
    spec = spec.substr(0, at);
    // START-END: both non-negative, so the first '-' separates them.
    const std::size_t dash = win.find('-');
    if (dash == std::string_view::npos) return fail("window " + quoted(win) + " is not START-END");
    if (!parse_number(win.substr(0, dash), f.start_s) || !parse_number(win.substr(dash + 1), f.end_s)) {
      return fail("window " + quoted(win) + " needs two numbers of seconds");
    }
    if (f.start_s < 0.0) return fail("window start is negative");
    if (!(f.end_s > f.start_s)) return fail("window end must be after its start");
  }
  // name[:arg[:arg]]
  std::array<std::string_view, 4> parts{};
  std::size_t n = 0;
  for (;;) {
    const std::size_t c = spec.find(':');
    if (n == parts.size()) return fail("too many ':' fields");
    parts[n++] = spec.substr(0, c);
    if (c == std::string_view::npos) break;
    spec = spec.substr(c + 1);
  }
  for (const KindName& k : kKinds) {
    if (k.name == parts[0]) kind = &k;
  }
  if (kind == nullptr) return fail("unknown fault " + quoted(parts[0]));
  f.kind = kind->kind;
  const int args = static_cast<int>(n) - 1;
  if (args != kind->args) {
    return fail(std::string(kind->name) + " takes " + std::to_string(kind->args) +
                " argument(s), got " + std::to_string(args));
  }
  switch (f.kind) {
    case FaultKind::kDrop:
    case FaultKind::kDuplicate:
    case FaultKind::kReorder:
    case FaultKind::kBitflip:
      if (!parse_number(parts[1], f.probability) || f.probability < 0.0 || f.probability > 1.0) {
        return fail("probability " + quoted(parts[1]) + " is not a number in [0, 1]");
      }
      break;
    case FaultKind::kDelay:
      if (!parse_number(parts[1], f.delay_ms) || f.delay_ms <= 0.0 || f.delay_ms > 10000.0) {
        return fail("delay " + quoted(parts[1]) + " is not a number of milliseconds in (0, 10000]");
      }
      break;
    case FaultKind::kSensorBias: {
      std::string_view sig = parts[1];
      if (sig == "x") sig = "pos_x";
      if (sig == "y") sig = "pos_y";
      if (sig == "z") sig = "pos_z";
      bool found = false;
      for (std::size_t i = 0; i < kSensorSignalCount; ++i) {
        if (kSignalNames[i] == sig) {
          f.signal = i;
          found = true;
        }
      }
      if (!found) return fail("unknown sensor signal " + quoted(parts[1]));
      if (!parse_number(parts[2], f.bias)) return fail("bias " + quoted(parts[2]) + " is not a number");
      break;
    }
    case FaultKind::kImuBiasJump: {
      bool found = false;
      for (std::size_t i = 0; i < kImuAxisCount; ++i) {
        if (kImuAxes[i] == parts[1]) {
          f.axis = i;
          found = true;
        }
      }
      if (!found) return fail("unknown IMU axis " + quoted(parts[1]) + " (gx gy gz [rad/s], ax ay az [m/s^2])");
      const double limit = f.axis < 3 ? kMaxGyroJump_radps : kMaxAccelJump_mps2;
      if (!parse_number(parts[2], f.bias) || std::fabs(f.bias) > limit) {
        return fail("bias jump " + quoted(parts[2]) + " is not a number within +-" + fmt(limit) +
                    (f.axis < 3 ? " rad/s" : " m/s^2"));
      }
      break;
    }
    case FaultKind::kGyroStuck: {
      bool found = false;
      for (std::size_t i = 0; i < kBodyAxes.size(); ++i) {
        if (kBodyAxes[i] == parts[1]) {
          f.axis = i;
          found = true;
        }
      }
      if (!found) return fail("unknown gyro axis " + quoted(parts[1]) + " (x, y or z, body frame)");
      break;
    }
    case FaultKind::kBaroStep:
      if (!parse_number(parts[1], f.bias) || std::fabs(f.bias) > kMaxBaroStep_m) {
        return fail("baro step " + quoted(parts[1]) + " is not a number of metres within +-" + fmt(kMaxBaroStep_m));
      }
      break;
    case FaultKind::kMagInterference:
      if (!parse_number(parts[1], f.bias) || std::fabs(f.bias) > kMaxMagField_gauss) {
        return fail("magnetic interference " + quoted(parts[1]) + " is not a number of gauss within +-" +
                    fmt(kMaxMagField_gauss));
      }
      break;
    case FaultKind::kBurst:
    case FaultKind::kFreeze:
    case FaultKind::kEscLink:
    case FaultKind::kGnssOutage:
      break;
  }
  return f;
}

std::string to_string(const FaultSpec& f) {
  std::string s;
  for (const KindName& k : kKinds) {
    if (k.kind == f.kind) s = std::string(k.name);
  }
  switch (f.kind) {
    case FaultKind::kDrop:
    case FaultKind::kDuplicate:
    case FaultKind::kReorder:
    case FaultKind::kBitflip: s += ":" + fmt(f.probability); break;
    case FaultKind::kDelay: s += ":" + fmt(f.delay_ms); break;
    case FaultKind::kSensorBias:
      s += ":" + std::string(sensor_signal_name(f.signal)) + ":" + fmt(f.bias);
      break;
    case FaultKind::kImuBiasJump: s += ":" + std::string(imu_axis_name(f.axis)) + ":" + fmt(f.bias); break;
    case FaultKind::kGyroStuck:
      s += ":" + std::string(f.axis < kBodyAxes.size() ? kBodyAxes[f.axis] : std::string_view{});
      break;
    case FaultKind::kBaroStep:
    case FaultKind::kMagInterference: s += ":" + fmt(f.bias); break;
    default: break;
  }
  if (f.start_s != 0.0 || std::isfinite(f.end_s)) {
    s += "@" + fmt(f.start_s) + "-" + fmt(f.end_s);
  }
  return s;
}

}  // namespace windhover::sitl
