// --fault on one process of a two-process flight: the faults meet the frames this process
// receives (windhover-fc: the sensor frames; windhover-plant: the rotor commands), so one flag set
// given to both processes faults each direction once. Fault windows run on flight time: the
// driver says when the flight starts (realtime) or which tick runs next (lockstep).
#pragma once

#include <cstdint>
#include <vector>

#include "firmware/control/period.hpp"
#include "hal/can_port.hpp"
#include "hal/clock.hpp"
#include "hal/mem/sim_clock.hpp"
#include "sitl/fault_injector.hpp"
#include "tools/lib/canproc/driver_env.hpp"

namespace windhover::tools {

class FaultLink final : public FlightTimeListener {
 public:
  /// inner: the driver's port. clock: the clock of the frames' receive stamps and of delays
  /// (realtime: the driver's; the plant in lockstep: its simulated clock); null: a tick clock of
  /// the link's own, set to k Ts before step k (the fc in lockstep).
  FaultLink(hal::CanPort& inner, const std::vector<sitl::FaultSpec>& specs, std::uint64_t seed,
            const hal::Clock* clock, sitl::LinkDirection outbound)
      : injector_(specs, seed),
        port_(inner, injector_, clock != nullptr ? *clock : tick_clock_, outbound,
              /*outbound_faults=*/false) {}
  FaultLink(const FaultLink&) = delete;
  FaultLink& operator=(const FaultLink&) = delete;

  /// The port to build the node on (the flight task or the plant node).
  [[nodiscard]] hal::CanPort& port() noexcept { return port_; }
  [[nodiscard]] const sitl::FaultCounters& counters() const noexcept { return injector_.counters(); }

  void armed(std::uint64_t origin_us) noexcept override { port_.set_origin_us(origin_us); }
  void before_step(std::uint64_t tick) noexcept override { tick_clock_.set_us(tick * control::kTs_us); }

 private:
  hal::SimClock tick_clock_;
  sitl::FaultInjector injector_;
  sitl::FaultyPort port_;
};

}  // namespace windhover::tools
