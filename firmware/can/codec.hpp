// The one CAN frame codec of windhover, used by the flight task and by the plant.
#pragma once

#include "firmware/can/dronecan.hpp"       // RawCommand, NodeStatus, TransferId
#include "firmware/can/e2e.hpp"            // CRC-8 SAE J1850, AliveCounter, RxStatus
#include "firmware/can/esc_scaling.hpp"    // rotor_speed_to_cmd, cmd_to_rotor_speed
#include "firmware/can/sensor_frames.hpp"  // SensorSample, encoders, receivers
#include "firmware/can/signal_table.hpp"   // kFrameSpecs, kSignals
#include "firmware/can/status_frame.hpp"   // the failsafe status frame 0x120
