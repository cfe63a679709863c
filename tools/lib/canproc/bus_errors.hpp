// Error frames as the drivers see them: counted by class and said on a stream when they
// happen (bus-off, the restart after it, the first error frame). Works on any hal::CanPort
// that delivers error frames (hal::CanFrame::error, id = the CAN_ERR_* class bits): the
// SocketCAN port does; the summary's full statistics come from the port itself.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "hal/can_frame.hpp"

namespace windhover::tools {

/// Linux error-frame classes (linux/can/error.h) the drivers react to.
inline constexpr std::uint32_t kErrClassBusOff = 0x040u;
inline constexpr std::uint32_t kErrClassRestarted = 0x100u;

class BusErrorReporter {
 public:
  BusErrorReporter(const char* program, std::string iface, std::FILE* out = stderr)
      : program_(program), iface_(std::move(iface)), out_(out) {}

  /// Call for every error frame read from the bus.
  void on_error_frame(const hal::CanFrame& frame) noexcept;

  [[nodiscard]] std::uint64_t error_frames() const noexcept { return errors_; }
  [[nodiscard]] std::uint64_t bus_off_events() const noexcept { return bus_off_events_; }
  [[nodiscard]] std::uint64_t restarts() const noexcept { return restarts_; }
  [[nodiscard]] bool bus_off() const noexcept { return bus_off_; }

 private:
  const char* program_;
  std::string iface_;
  std::FILE* out_;
  std::uint64_t errors_ = 0, bus_off_events_ = 0, restarts_ = 0;
  bool bus_off_ = false;
};

}  // namespace windhover::tools
