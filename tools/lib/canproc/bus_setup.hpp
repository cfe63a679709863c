// What windhover-fc and windhover-plant share about the bus: the flags every two-process
// program takes (their definition on a command line: process_flags.hpp), the receive filters
// of each side (the summaries: process_summary.hpp).
#pragma once


#include <cstdint>
#include <string>
#include <vector>

#include "hal/socketcan/socketcan_port.hpp"
#include "tools/lib/io/input_file.hpp"

namespace windhover::tools {

enum class ProcessMode : std::uint8_t { kLockstep, kRealtime };

struct ProcessFlags {
  std::string iface = "vcan0";
  std::string mode = "lockstep";
  std::string log_path;  ///< candump-format log of the traffic the process sees; empty: none
  std::vector<NamedPath> inputs;  ///< the files the process read (--scenario, --weights): --log must not be one
  bool json = false;
  [[nodiscard]] ProcessMode process_mode() const noexcept {
    return mode == "realtime" ? ProcessMode::kRealtime : ProcessMode::kLockstep;
  }
};

/// Filters of the flight controller: sensor snapshot 0x100..0x107, truth 0x1F0..0x1F1, and,
/// when it logs, its own RawCommand and NodeStatus (own frames pass the filters too).
/// real_sensors: also the sensor messages of the mocap and gnss profiles (RawIMU, Fix2,
/// StaticPressure, MagneticFieldStrength2 from any node; the mocap frames 0x110..0x113) and,
/// when it logs, its own SIM_TICK_DONE.
std::vector<hal::socketcan::Filter> flight_controller_filters(std::uint8_t node_id, bool own_frames,
                                                              bool real_sensors = false);
/// Filters of the plant: RawCommand and NodeStatus from any node (an ESC obeys whoever
/// commands it; the heartbeat tells whether the flight controller lives), a fault proxy's
/// SIM_TICK_DONE (tools/lib/canproc/tick_done.hpp), and, when it logs,
/// its own sensor and truth frames.
std::vector<hal::socketcan::Filter> plant_filters(bool own_frames);

}  // namespace windhover::tools
