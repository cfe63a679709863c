// Fault specifications for seeded fault injection on the CAN link (docs/faults.md):
//   drop:P            each frame lost with probability P
//   burst             every frame lost
//   delay:MS          every frame delivered MS milliseconds late
//   duplicate:P       each frame delivered twice with probability P
//   reorder:P         each frame held back behind the next one with probability P
//   bitflip:P         one random data bit of each frame flipped with probability P
//   freeze            sensor values stop changing while the counters advance
//   esc-link          rotor commands not delivered
//   sensor-bias:SIGNAL:VALUE  VALUE (in the signal's unit) added to one sensor signal
//                     (pos_x ... rate_r as in docs/can-protocol.md; x, y, z mean pos_x, pos_y, pos_z)
// each optionally limited to a window @START-END in seconds of flight time (START <= t < END),
// e.g. drop:0.1@0-15, burst@5-5.2, freeze@6-15.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace windhover::sitl {

enum class FaultKind : std::uint8_t {
  kDrop,
  kBurst,
  kDelay,
  kDuplicate,
  kReorder,
  kBitflip,
  kFreeze,
  kEscLink,
  kSensorBias,
};

struct FaultSpec {
  FaultKind kind = FaultKind::kDrop;
  double probability = 1.0;   ///< drop, duplicate, reorder, bitflip; 1 for the others
  double delay_ms = 0.0;      ///< delay
  std::size_t signal = 0;     ///< sensor-bias: index into the sensor signals (0 pos_x .. 14 rate_r)
  double bias = 0.0;          ///< sensor-bias, in the signal's unit
  double start_s = 0.0;
  double end_s = std::numeric_limits<double>::infinity();

  [[nodiscard]] bool active(double t_s) const noexcept { return t_s >= start_s && t_s < end_s; }
};

/// Every kind's syntax, comma-separated ("drop:P, burst, delay:MS, ..."), from the one table
/// the parser uses.
std::string fault_kinds_syntax();

/// Parses one SPEC; on failure returns nullopt and says what is wrong in error.
std::optional<FaultSpec> parse_fault_spec(std::string_view spec, std::string& error);

/// The canonical text of a spec (parse_fault_spec(to_string(s)) gives s back).
std::string to_string(const FaultSpec& spec);

/// Name of the sensor signal `index` (0 pos_x .. 14 rate_r), as sensor-bias takes it.
std::string_view sensor_signal_name(std::size_t index) noexcept;
inline constexpr std::size_t kSensorSignalCount = 15;

}  // namespace windhover::sitl
