// The flags every two-process program takes (windhover-fc, windhover-plant) on its command
// line. Inline, for the options parsers only: they hold CLI11 already, and the bus set-up
// (bus_setup.cpp) then needs none of it.
#pragma once

#include <CLI/CLI.hpp>

#include "tools/lib/canproc/bus_setup.hpp"
#include "tools/lib/cli/checks.hpp"

namespace windhover::tools {

/// --iface, --mode {lockstep,realtime}, --log FILE, --json.
inline void add_process_flags(CLI::App& app, ProcessFlags& fl) {
  app.add_option("--iface", fl.iface, "CAN interface (SocketCAN), e.g. vcan0 or can0")
      ->check(iface_name())
      ->capture_default_str();
  app.add_option("--mode", fl.mode,
                 "lockstep: one tick per sensor snapshot/rotor command exchange, deterministic; "
                 "realtime: fixed 10 ms periods on the wall clock")
      ->check(CLI::IsMember({"lockstep", "realtime"}))
      ->capture_default_str();
  app.add_option("--log", fl.log_path,
                 "write every frame this process sees or sends to FILE, candump -l format, "
                 "kernel timestamps");
  app.add_flag("--json", fl.json, "print one JSON summary object on stdout");
}

}  // namespace windhover::tools
