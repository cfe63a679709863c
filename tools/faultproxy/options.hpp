// windhover-faultproxy's command line (tools/faultproxy/main.cpp), parsed apart from the bus
// so that the parser can be tested and fuzzed on its own (tests/fuzz/fuzz_tool_cli.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sitl/fault_spec.hpp"
#include "tools/lib/cli/cli_parse.hpp"
#include "tools/lib/faults/relay.hpp"

namespace windhover::tools {

struct FaultProxyOptions {
  std::string fc_iface;     ///< the flight controller's interface (windhover-fc --iface)
  std::string plant_iface;  ///< the plant's interface (windhover-plant --iface)
  std::string mode = "lockstep";
  std::vector<sitl::FaultSpec> faults;
  std::uint64_t seed = 1;
  RelaySettings relay;
  bool json = false;
  [[nodiscard]] RelayMode relay_mode() const noexcept {
    return mode == "realtime" ? RelayMode::kRealtime : RelayMode::kLockstep;
  }
};

/// Parses windhover-faultproxy's argv into o; nothing is printed, nothing exits, nothing
/// throws, and no interface is opened.
CliParse parse_faultproxy_options(int argc, const char* const* argv, FaultProxyOptions& o);

}  // namespace windhover::tools
