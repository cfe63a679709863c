// windhover-faultproxy: a process between two SocketCAN interfaces that relays every frame
// from the flight controller's side to the plant's and back, through the seeded fault layer
// (sitl::FaultInjector) that windhover-sim and the fc/plant processes use in-process. The
// relay, its flight time and its exit are FaultRelay's and run_relay's
// (tools/lib/faults/relay.hpp); here: the flags, the two sockets, waiting on both, the summary.
#include <poll.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <utility>
#include <algorithm>
#include <string>

#include "hal/socketcan/socketcan_port.hpp"
#include "tools/lib/canproc/process_summary.hpp"
#include "tools/lib/canproc/rt_timing.hpp"
#include "tools/faultproxy/options.hpp"
#include "tools/lib/faults/relay.hpp"
#include "tools/lib/io/output_file.hpp"

namespace wt = windhover::tools;
namespace sc = windhover::hal::socketcan;

namespace {

constexpr const char* kProgram = "windhover-faultproxy";
constexpr int kExitNoTraffic = 1;  // nothing on either interface within --start-timeout
constexpr int kExitSetup = 2;      // an interface that cannot be opened, a socket error

// Both sockets, CLOCK_MONOTONIC, SIGINT/SIGTERM.
class SocketPairEnv final : public wt::RelayEnv {
 public:
  SocketPairEnv(const sc::SocketCanPort& a, const sc::SocketCanPort& b) noexcept : a_(a), b_(b) {}
  [[nodiscard]] std::uint64_t now_us() const noexcept override { return sc::monotonic_now_us(); }
  bool wait_readable(std::int64_t timeout_us) noexcept override {
    pollfd fds[2] = {{a_.fd(), POLLIN, 0}, {b_.fd(), POLLIN, 0}};
    // Rounded up to whole milliseconds, so a due frame is not polled for in a busy loop.
    const int ms = timeout_us < 0 ? -1 : static_cast<int>(std::min<std::int64_t>((timeout_us + 999) / 1000, 60'000));
    const int r = ::poll(fds, 2, ms);
    if (r < 0) return errno == EINTR;  // a signal: the loop looks at stop_requested()
    for (const pollfd& p : fds) {
      if ((p.revents & (POLLERR | POLLNVAL)) != 0) return false;
    }
    return true;
  }
  [[nodiscard]] bool stop_requested() const noexcept override { return wt::stop_requested(); }

 private:
  const sc::SocketCanPort& a_;
  const sc::SocketCanPort& b_;
};

std::unique_ptr<sc::SocketCanPort> open_side(const std::string& iface, const char* flag) {
  sc::Options opt;
  opt.iface = iface;  // every data frame, and error frames (counted, not relayed)
  sc::SocketCanPort::OpenResult r = sc::SocketCanPort::open(opt);
  if (!r.port) std::fprintf(stderr, "%s: %s %s: %s\n", kProgram, flag, iface.c_str(), r.error.c_str());
  return std::move(r.port);
}

}  // namespace

int main(int argc, char** argv) {
  wt::FaultProxyOptions o;
  if (const wt::CliParse p = wt::parse_faultproxy_options(argc, argv, o); !p.run) return wt::finish(p);
  const std::unique_ptr<sc::SocketCanPort> fc_port = open_side(o.fc_iface, "--fc-iface");
  if (!fc_port) return kExitSetup;
  const std::unique_ptr<sc::SocketCanPort> plant_port = open_side(o.plant_iface, "--plant-iface");
  if (!plant_port) return kExitSetup;
  wt::install_stop_handlers();

  windhover::sitl::FaultInjector injector(o.faults, o.seed);
  sc::MonotonicClock clock;
  wt::FaultRelay relay(*fc_port, *plant_port, injector, o.relay_mode(), clock);
  SocketPairEnv env(*fc_port, *plant_port);
  std::fprintf(stderr, "%s: ready, relaying %s (fc) <-> %s (plant) in %s mode, %zu fault(s), seed %llu\n",
               kProgram, o.fc_iface.c_str(), o.plant_iface.c_str(), o.mode.c_str(), o.faults.size(),
               static_cast<unsigned long long>(o.seed));
  std::fflush(stderr);
  const wt::RelayExit why = wt::run_relay(relay, env, o.relay);

  wt::FaultProxySummary sum{kProgram, o.fc_iface, o.plant_iface, o.mode, o.seed, o.json, &o.faults,
                            wt::to_string(why), &relay, injector.counters(), fc_port->stats(),
                            plant_port->stats()};
  wt::print_faultproxy_summary(stdout, sum);
  if (!wt::stdout_ok(kProgram)) return kExitSetup;
  if (why == wt::RelayExit::kNoTraffic) {
    std::fprintf(stderr, "%s: no frame on %s or %s within %.1f s (are windhover-fc and windhover-plant running?)\n",
                 kProgram, o.fc_iface.c_str(), o.plant_iface.c_str(), o.relay.start_timeout_s);
    return kExitNoTraffic;
  }
  if (why == wt::RelayExit::kPortError) {
    std::fprintf(stderr, "%s: CAN socket error on %s or %s\n", kProgram, o.fc_iface.c_str(), o.plant_iface.c_str());
    return kExitSetup;
  }
  return 0;
}
