// What windhover-fc and windhover-plant do alike on a SocketCAN interface: open the port with
// their receive filters and, with --log, the candump log of everything it sees; the real-time
// set-up and the stop handlers; and the driver environment of a real process (SocketEnv).
#pragma once

#include <memory>
#include <vector>

#include "hal/socketcan/socketcan_port.hpp"
#include "tools/lib/canproc/bus_setup.hpp"
#include "tools/lib/canproc/driver_env.hpp"
#include "tools/lib/io/trace_writer.hpp"

namespace windhover::tools {

/// CLOCK_MONOTONIC, clock_nanosleep on it, poll on the socket, SIGINT/SIGTERM.
class SocketEnv final : public DriverEnv {
 public:
  explicit SocketEnv(hal::socketcan::SocketCanPort& port) noexcept : port_(port) {}
  [[nodiscard]] const hal::Clock& clock() const noexcept override { return clock_; }
  bool sleep_until_us(std::uint64_t deadline_us) noexcept override;
  bool wait_readable(std::int64_t timeout_us) noexcept override;
  [[nodiscard]] bool stop_requested() const noexcept override;

 private:
  hal::socketcan::SocketCanPort& port_;
  hal::socketcan::MonotonicClock clock_;
};

struct ProcessBus {
  std::unique_ptr<hal::socketcan::SocketCanPort> port;
  std::unique_ptr<TraceWriter> log;  ///< null without --log

  /// Closes the log; false (said on stderr, prefixed with program) when writing it failed.
  bool close_log(const char* program, const ProcessFlags& flags);
};

/// Opens flags.iface with the filters (own frames are observed when logging), the --log file,
/// then prepares the process: real-time set-up in realtime mode (rt_priority > 0: SCHED_FIFO)
/// and the stop handlers. On failure says why on stderr (prefixed with program) and returns
/// false: the caller exits with its setup error code.
bool open_process_bus(const char* program, const ProcessFlags& flags,
                      std::vector<hal::socketcan::Filter> filters, int rt_priority, ProcessBus& out);

}  // namespace windhover::tools
