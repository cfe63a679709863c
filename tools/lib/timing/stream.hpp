// The sensor stream windhover-wcet times the flight task over: the frames the flight task
// receives at each tick, recorded from lockstep flights of a scenario with the plant, in
// episodes (a fresh flight task and plant each), some with injected sensor faults that force
// the estimators' expensive paths:
//   plain   the scenario as it is: collecting, the three offline trainings (every kind of
//           batch unit), online learning through the payload and wind steps;
//   stuck   from t = 5 s the sensors report a level hover on the reference with a constant
//           acceleration (zero horizontally; vertically the controller's own command rZ, which
//           makes the mass target the estimate the controller used): a stuck sensor. The networks' inputs and targets stop
//           changing, no online LM step can lower the window error, and every iteration runs
//           all its mu trials;
//   reset   stuck with the pitch held at 0.3 rad and the altitude reading alternating +-A
//           about the reference: the thrust command alternates, so the X network's target
//           alternates at one and the same input; its window error cannot fall, and 50 ticks
//           after every offline training the divergence guard resets it (fallback to nominal,
//           collecting, a new offline training while the other networks learn online).
// A snapshot is dropped every drop_every ticks (the flight task holds its estimates).
// On a sensor profile (mocap, gnss) the frames are the plant's sensor messages (RawIMU, Fix2,
// StaticPressure, MagneticFieldStrength2, the mocap frames; sitl/sensor_node.hpp) and the flight
// task flies on its EKF; every message of a dropped tick is lost. stuck and reset act on the
// snapshot frames, so a sensor profile has plain episodes only (windhover-wcet refuses the others).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hal/can_frame.hpp"
#include "sitl/sensors/sensor_params.hpp"
#include "tools/lib/scenario/scenario.hpp"

namespace windhover::tools::wcet {

enum class Episode : std::uint8_t { kPlain, kStuck, kReset };
std::string_view name(Episode e) noexcept;

/// The estimators' work schedule (estimation::BankConfig), given to every flight task of the
/// stream on the host and in the image. Default: the default schedule (estimation/schedule.hpp);
/// batch_units_per_tick 0 keeps the bank's default.
struct WorkSchedule {
  int batch_units_per_tick = 0;
  nn::BatchSchedule batch = estimation::kDefaultSchedule.batch;
  int online_trials_per_tick = estimation::kDefaultSchedule.online_trials_per_tick;
  void apply(estimation::BankConfig& b) const noexcept {
    if (batch_units_per_tick > 0) b.batch_units_per_tick = batch_units_per_tick;
    b.batch_schedule = batch;
    b.online_trials_per_tick = online_trials_per_tick;
  }
};

struct StreamConfig {
  Scenario scenario{};                ///< the flight of every episode (seed + episode index)
  std::uint64_t min_ticks = 100'000;  ///< episodes are added until the stream is this long
  std::vector<Episode> cycle{Episode::kPlain, Episode::kStuck, Episode::kReset};
  double stuck_from_s = 5.0;
  double reset_altitude_step_m = 0.3;  ///< A of the reset episode  ///< A of the reset episode
  std::uint64_t drop_every = 997;      ///< 0: never drop a snapshot
  WorkSchedule schedule{};
};

/// One tick of the stream: the frames the flight task finds on its port before step().
struct StreamTick {
  std::uint32_t first = 0;  ///< index into Stream::frames
  std::uint16_t count = 0;
  bool episode_start = false;  ///< a fresh flight task starts at this tick
};

struct Stream {
  trajectory::Kind trajectory = trajectory::Kind::kHelicalLemniscate;
  estimation::Mode estimator = estimation::Mode::kNeuro;
  std::vector<hal::CanFrame> frames;
  std::vector<StreamTick> ticks;
  std::vector<Episode> episodes;             ///< kind of each episode, in order
  std::vector<std::uint64_t> episode_seeds;  ///< scenario seed of each episode
  /// The rotor commands the recording flight task sent, one word per tick (a checksum of the
  /// RawCommand bytes, 0 without one): a replay must reproduce them exactly.
  std::vector<std::uint32_t> command_digest;
  WorkSchedule schedule{};
  sitl::SensorProfile sensors = sitl::SensorProfile::kIdeal;  ///< what the frames carry
  /// The flight configuration as a command line of image_config.hpp's tokens, the program name
  /// first (windhover-pil's image_args of the first episode): the image builds its flight tasks
  /// from it, NavConfig included, and takes each episode's seed from the seeds.
  std::string config_line;
};

/// The flight configuration of episode i (what the recording and every replay construct).
app::FlightConfig episode_config(const StreamConfig& cfg, const Stream& s, std::size_t episode);

Stream record_stream(const StreamConfig& cfg);

/// FNV-1a of a frame's id and bytes (the command digest).
std::uint32_t frame_digest(const hal::CanFrame& f) noexcept;

/// Binary stream file for the Cortex-M7 image (little-endian u32 words): "WHST", version 4,
/// trajectory, estimator mode, ticks, frames, episodes, the work schedule (batch units per
/// tick, accumulate rows, trial rows, factor multiply-adds, online trials per tick, packing
/// tick budget), the length of the configuration line, each episode's seed, the line
/// (padded with spaces to whole words); then per tick
/// (count | episode_start << 16), the recorded command digest, and count frames of 16 bytes
/// (id | extended << 31, len, 8 data bytes).
bool write_stream_file(const Stream& s, const std::string& path, std::string& error);

}  // namespace windhover::tools::wcet
