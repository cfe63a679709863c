// One processor-in-the-loop flight: the plant (the SITL plant node, as windhover-sim flies it)
// on the host, the flight image in QEMU, the CAN frames of the flight as SLCAN lines over the
// image's UART, in lockstep.
//
// Per tick k, as in LockstepFlight: the plant publishes the sensor and truth frames of t_k;
// they go to the image as SLCAN lines followed by "A" (poll); the image runs one control step
// and answers with its frames (rotor command, node status) and "A"; those go on the plant's
// bus; the ESCs take them; the plant integrates [t_k, t_k+1]. The image never reads a clock,
// so a PIL flight is deterministic without -icount.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "hal/bus_observer.hpp"
#include "tools/lib/pil/qemu_process.hpp"
#include "tools/lib/runner/lockstep_flight.hpp"
#include "tools/lib/runner/plant_rig.hpp"
#include "tools/lib/scenario/scenario.hpp"

namespace windhover::tools {

/// The image's command line for a flight configuration (image_config.hpp's format).
std::vector<std::string> image_args(const app::FlightConfig& cfg);

struct PilResult {
  bool ok = false;
  std::string error;
  RunResult run{};
  double wall_time_s = 0.0;
  /// The rotor command the image sent at each tick (ticks without one: no entry).
  std::map<std::uint64_t, std::array<std::int16_t, 4>> commands;
  /// The counters the image reported when it closed (key=value of its last line).
  std::map<std::string, std::uint64_t> image_counters;
  std::string image_output;  ///< what the image printed (semihosting)
};

/// The flight-task counters of r (and the image's receive overflows) from the image's closing
/// report; a key the image did not report counts 0.
void image_counters_to_run(const std::map<std::string, std::uint64_t>& counters, RunResult& r);

PilResult run_pil(const Scenario& scenario, const QemuOptions& qemu, double tick_timeout_s,
                  hal::BusObserver* bus_observer = nullptr);

/// The rotor commands windhover-sim's flight of the same scenario sends, per tick.
std::map<std::uint64_t, std::array<std::int16_t, 4>> sitl_commands(const Scenario& scenario,
                                                                  RunResult& result);

}  // namespace windhover::tools
