#include "tools/lib/io/trace_header.hpp"

#include <charconv>
#include <cstdio>
#include <sstream>

#include "firmware/estimation/bootstrap.hpp"
#include "firmware/estimation/mode.hpp"
#include "firmware/estimation/schedule.hpp"
#include "firmware/trajectory/trajectory.hpp"
#include "sitl/payload.hpp"
#include "sitl/wind_profile.hpp"

namespace windhover::tools {

std::string trace_header(const Scenario& sc) {
  char duration[32];
  std::snprintf(duration, sizeof duration, "%.17g", sc.duration_s);
  std::string s(kTraceHeaderTag);
  s += ' ';
  s += kTraceHeaderVersion;
  s += " trajectory=" + std::string(trajectory::name(sc.trajectory));
  s += " payload=" + std::string(sitl::name(sc.payload));
  s += " wind=" + std::string(sitl::name(sc.wind));
  s += " estimator=" + std::string(estimation::name(sc.estimator));
  s += std::string(" esc=") + (sc.vehicle.reversible_rotors ? "reversible" : "forward-only");
  s += " seed=" + std::to_string(sc.seed);
  s += std::string(" duration=") + duration;
  s += std::string(" mass-handover=") + (sc.estimator_settings.mass_handover ? "on" : "off");
  // The schedule's name; a scenario file's own cut keys are not recorded (docs/replay.md).
  s += " schedule=" +
       std::string(estimation::name(sc.estimator_settings.schedule.value_or(estimation::kDefaultSchedule.schedule)));
  s += " bootstrap=" + std::string(estimation::name(sc.estimator_settings.bootstrap));
  // Real sensors change what the flight task is configured with (FlightConfig::nav); ideal
  // traces keep the header they always had.
  if (sc.sensors.profile != sitl::SensorProfile::kIdeal) {
    s += " sensors=" + std::string(sitl::name(sc.sensors.profile));
  }
  return s;
}

bool read_trace_header(const std::vector<std::string>& comments, ScenarioFlags& flags, bool& found,
                       std::string& error) {
  found = false;
  for (const std::string& c : comments) {
    std::istringstream words(c);
    std::string tag, version;
    words >> tag;
    if (tag != kTraceHeaderTag) continue;
    found = true;
    words >> version;
    if (version != kTraceHeaderVersion && version != kTraceHeaderVersion2 && version != kTraceHeaderVersion1) {
      error = "trace header version '" + version + "' is not " + std::string(kTraceHeaderVersion) + " (or " +
              std::string(kTraceHeaderVersion2) + ", " + std::string(kTraceHeaderVersion1) + ")";
      return false;
    }
    ScenarioFlags f = flags;
    if (version == kTraceHeaderVersion1) {  // what a v1 trace was recorded under
      f.schedule = estimation::name(estimation::Schedule::kCoarse);
      f.mass_handover = "off";
    }
    // v1 and v2 traces were recorded before the bootstrap: the nominal values covered the
    // networks' collection.
    if (version != kTraceHeaderVersion) f.bootstrap = estimation::name(estimation::Bootstrap::kNone);
    std::string kv;
    while (words >> kv) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos) {
        error = "trace header item '" + kv + "' is not key=value";
        return false;
      }
      const std::string key = kv.substr(0, eq);
      const std::string value = kv.substr(eq + 1);
      bool ok = true;
      if (key == "trajectory") {
        ok = trajectory::from_name(value).has_value();
        f.trajectory = value;
      } else if (key == "payload") {
        ok = sitl::payload_from_name(value).has_value();
        f.payload = value;
      } else if (key == "wind") {
        ok = sitl::wind_from_name(value).has_value();
        f.wind = value;
      } else if (key == "estimator") {
        ok = estimation::mode_from_name(value).has_value();
        f.estimator = value;
      } else if (key == "esc") {
        ok = value == "reversible" || value == "forward-only";
        f.esc = value;
      } else if (key == "seed") {
        const auto r = std::from_chars(value.data(), value.data() + value.size(), f.seed);
        ok = r.ec == std::errc{} && r.ptr == value.data() + value.size();
      } else if (key == "duration") {
        try {
          std::size_t used = 0;
          f.duration_s = std::stod(value, &used);
          ok = used == value.size() && f.duration_s > 0.0;
        } catch (...) {
          ok = false;
        }
      } else if (key == "mass-handover" && version != kTraceHeaderVersion1) {
        ok = value == "on" || value == "off";
        f.mass_handover = value;
      } else if (key == "schedule" && version != kTraceHeaderVersion1) {
        ok = estimation::schedule_from_name(value).has_value();
        f.schedule = value;
      } else if (key == "bootstrap" && version == kTraceHeaderVersion) {
        ok = estimation::bootstrap_from_name(value).has_value();
        f.bootstrap = value;
      } else if (key == "sensors" && version != kTraceHeaderVersion1) {
        ok = sitl::sensor_profile_from_name(value).has_value();
        f.sensors = value;
      } else {
        error = "trace header key '" + key + "' is unknown";
        return false;
      }
      if (!ok) {
        error = "trace header value '" + kv + "' is not valid";
        return false;
      }
    }
    flags = f;
    return true;
  }
  return true;
}

}  // namespace windhover::tools
