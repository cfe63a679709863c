#include "tools/lib/canproc/socket_process.hpp"

#include <cstdio>

#include "tools/lib/canproc/rt_timing.hpp"
#include "tools/lib/io/input_file.hpp"
#include "tools/lib/io/output_file.hpp"

namespace windhover::tools {

namespace sc = hal::socketcan;

bool SocketEnv::sleep_until_us(std::uint64_t deadline_us) noexcept { return tools::sleep_until_us(deadline_us); }

bool SocketEnv::wait_readable(std::int64_t timeout_us) noexcept {
  return port_.wait_readable(timeout_us) != sc::WaitResult::kError;
}

bool SocketEnv::stop_requested() const noexcept { return tools::stop_requested(); }

bool ProcessBus::close_log(const char* program, const ProcessFlags& flags) {
  if (!log || log->close()) return true;
  std::fprintf(stderr, "%s: error writing --log %s\n", program, flags.log_path.c_str());
  return false;
}

bool open_process_bus(const char* program, const ProcessFlags& flags, std::vector<sc::Filter> filters,
                      int rt_priority, ProcessBus& out) {
  const bool logging = !flags.log_path.empty();
  // A bad --log path is refused before the bus is touched.
  std::string error;
  if (logging && !check_output_paths(flags.inputs, {{"--log", flags.log_path}}, error)) {
    std::fprintf(stderr, "%s: cannot write %s\n", program, error.c_str());
    return false;
  }
  sc::Options opt;
  opt.iface = flags.iface;
  opt.filters = std::move(filters);
  opt.observe_own_frames = logging;
  sc::SocketCanPort::OpenResult opened = sc::SocketCanPort::open(opt);
  if (!opened.port) {
    std::fprintf(stderr, "%s: %s\n", program, opened.error.c_str());
    return false;
  }
  out.port = std::move(opened.port);
  if (logging) {
    out.log = std::make_unique<TraceWriter>(flags.log_path, flags.iface, TraceWriter::Naming::kLive);
    if (!out.log->ok()) {
      std::fprintf(stderr, "%s: cannot write --log %s\n", program, flags.log_path.c_str());
      return false;
    }
    out.port->set_observer(out.log.get());
  }
  if (flags.process_mode() == ProcessMode::kRealtime) prepare_realtime(program, rt_priority);
  install_stop_handlers();
  return true;
}

}  // namespace windhover::tools
