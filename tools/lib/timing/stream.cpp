#include "tools/lib/timing/stream.hpp"
#include "tools/lib/io/output_file.hpp"

#include "firmware/image/wcet_exchange.hpp"

#include "tools/lib/runner/plant_rig.hpp"

#include <cstdio>
#include <deque>
#include <memory>

#include "firmware/app/flight_task.hpp"
#include "firmware/can/dronecan.hpp"
#include "firmware/can/sensor_frames.hpp"
#include "firmware/trajectory/trajectory.hpp"
#include "sitl/esc.hpp"
#include "sitl/plant_node.hpp"
#include "sitl/sensor_node.hpp"
#include "tools/lib/pil/pil_flight.hpp"

namespace windhover::tools::wcet {

namespace {

/// The recording flight task's port: frames queued for it, frames it sent.
class CollectPort final : public hal::CanPort {
 public:
  hal::SendStatus send(const hal::CanFrame& f) noexcept override {
    sent.push_back(f);
    return hal::SendStatus::kOk;
  }
  bool receive(hal::ReceivedFrame& out) noexcept override {
    if (inbox.empty()) return false;
    out.frame = inbox.front();
    out.timestamp_us = now_us;
    inbox.pop_front();
    return true;
  }
  std::deque<hal::CanFrame> inbox;
  std::vector<hal::CanFrame> sent;
  std::uint64_t now_us = 0;
};

/// Captures what the plant's sensor node sends in one tick (the sensor profiles' messages).
class CapturePort final : public hal::CanPort {
 public:
  hal::SendStatus send(const hal::CanFrame& f) noexcept override {
    frames.push_back(f);
    return hal::SendStatus::kOk;
  }
  bool receive(hal::ReceivedFrame&) noexcept override { return false; }
  std::vector<hal::CanFrame> frames;
};

Scenario episode_scenario(const StreamConfig& cfg, std::uint64_t seed) {
  Scenario sc = cfg.scenario;
  sc.seed = seed;
  return sc;
}

}  // namespace

std::string_view name(Episode e) noexcept {
  switch (e) {
    case Episode::kPlain: return "plain";
    case Episode::kStuck: return "stuck";
    case Episode::kReset: return "reset";
  }
  return "unknown";
}

std::uint32_t frame_digest(const hal::CanFrame& f) noexcept {
  std::uint32_t h = 2166136261u;
  auto mix = [&h](std::uint8_t b) {
    h ^= b;
    h *= 16777619u;
  };
  for (int i = 0; i < 4; ++i) mix(static_cast<std::uint8_t>(f.id >> (8 * i)));
  for (std::uint8_t i = 0; i < f.len && i < 8; ++i) mix(f.data[i]);
  return h;
}

app::FlightConfig episode_config(const StreamConfig& cfg, const Stream& s, std::size_t episode) {
  app::FlightConfig f = flight_config(episode_scenario(cfg, s.episode_seeds.at(episode)));
  s.schedule.apply(f.estimators);
  return f;
}

Stream record_stream(const StreamConfig& cfg) {
  Stream s;
  s.trajectory = cfg.scenario.trajectory.kind;
  s.estimator = cfg.scenario.estimator;
  s.schedule = cfg.schedule;
  s.sensors = cfg.scenario.sensors.profile;
  const double period_s = control::kTs_s;
  for (std::size_t e = 0; s.ticks.size() < cfg.min_ticks; ++e) {
    const Episode kind = cfg.cycle.empty() ? Episode::kPlain : cfg.cycle[e % cfg.cycle.size()];
    const std::uint64_t seed = cfg.scenario.seed + e;
    s.episodes.push_back(kind);
    s.episode_seeds.push_back(seed);
    const Scenario sc = episode_scenario(cfg, seed);
    PlantRig rig(sc);
    sitl::Plant& plant = rig.plant();
    sitl::EscBank escs(plant.config().airframe.esc);
    auto port = std::make_unique<CollectPort>();
    app::FlightConfig fcfg = flight_config(sc);
    cfg.schedule.apply(fcfg.estimators);
    auto fc = std::make_unique<app::FlightTask>(fcfg, *port);
    // A sensor profile (mocap, gnss): the plant's sensor models on the bus as a real flight
    // sends them (sitl/sensor_node.hpp, as PlantNode::publish), the flight task on its EKF.
    const bool real_sensors = plant.sensors().active();
    sitl::SensorBusConfig bus;
    bus.period_s = plant.config().period_s;
    sitl::SensorPublisher publisher(bus);
    CapturePort published;
    can::AliveCounter sensor_counter{};
    can::AliveCounter truth_counter{};
    bool alternating = false;
    double stuck_acc_z_mps2 = 0.0;
    const std::uint64_t steps = last_tick(sc);  // control steps k = 0 .. last - 1
    for (std::uint64_t k = 0; k < steps; ++k) {
      const std::uint64_t now_us = k * 10'000u;
      const double t_s = static_cast<double>(k) * period_s;
      port->now_us = now_us;
      StreamTick tick;
      tick.first = static_cast<std::uint32_t>(s.frames.size());
      tick.episode_start = k == 0;

      can::SensorSample smp = sitl::sensor_sample(plant.sense(), k);
      if (kind != Episode::kPlain && t_s >= cfg.stuck_from_s) {
        smp.pos_m = trajectory::reference_m(sc.trajectory, t_s);
        // The velocity the position law's D terms compare with the reference's own rate
        // ((r(t) - r(t - Ts)) / Ts, docs/model.md "PID discretisation"): equal to it, so the
        // outer loops see no error at all and the networks' inputs and targets stop changing.
        const std::array<double, 3> before = trajectory::reference_m(sc.trajectory, t_s - period_s);
        for (std::size_t i = 0; i < 3; ++i) smp.vel_mps[i] = (smp.pos_m[i] - before[i]) / period_s;
        // Vertically, the acceleration the controller commanded for the period (rZ): with it
        // the mass target is the estimate the controller used, a fixed point.
        stuck_acc_z_mps2 = fc->telemetry().accel_cmd_mps2[2];
        smp.acc_mps2 = {0.0, 0.0, stuck_acc_z_mps2};
        smp.att_rad = {};
        smp.rate_radps = {};
        if (kind == Episode::kReset) {
          // Pitch held at 0.3 rad and, once the X network is ready, the altitude reading
          // alternating +-A: the controller's thrust alternates, so the X target
          // (-sin(theta) b u1 / m_est - Xdd) alternates at one and the same network input.
          smp.att_rad[1] = 0.3;
          alternating = alternating || fc->estimator().bank().dist_x().ready();
          if (alternating) {
            const double sign = k % 2 == 0 ? 1.0 : -1.0;
            smp.pos_m[2] += sign * cfg.reset_altitude_step_m;
            // and the climb rate that goes with it (from -A to +A in one period), which the
            // position law's D term takes: the thrust alternates as hard as when it
            // differenced the altitude.
            smp.vel_mps[2] += sign * 2.0 * cfg.reset_altitude_step_m / period_s;
          }
        }
      }
      const bool drop = cfg.drop_every != 0 && k != 0 && k % cfg.drop_every == 0;
      if (real_sensors) {
        // Every message of the tick lost together (its RawIMU interval among them).
        published.frames.clear();
        publisher.publish(plant.sensors().output(), published);
        if (!drop) s.frames.insert(s.frames.end(), published.frames.begin(), published.frames.end());
      } else {
        std::array<hal::CanFrame, can::kSensorFrameCount> sf;
        (void)can::encode_sensor_frames(smp, sensor_counter, sf);
        sensor_counter.advance();
        if (!drop) {
          for (const hal::CanFrame& f : sf) s.frames.push_back(f);
        }
      }
      const sitl::PlantTruth truth = plant.truth();
      std::array<hal::CanFrame, can::kTruthFrameCount> tf;
      (void)can::encode_truth_frames({truth.mass_kg, truth.dist_mps2}, truth_counter, tf);
      truth_counter.advance();
      for (const hal::CanFrame& f : tf) s.frames.push_back(f);
      tick.count = static_cast<std::uint16_t>(s.frames.size() - tick.first);
      s.ticks.push_back(tick);
      for (std::uint32_t i = tick.first; i < s.frames.size(); ++i) port->inbox.push_back(s.frames[i]);

      fc->step();

      std::uint32_t digest = 0;
      for (const hal::CanFrame& f : port->sent) {
        can::dronecan::RawCommand cmd;
        can::dronecan::TransferInfo info;
        if (can::dronecan::decode_raw_command(f, cmd, info) != can::dronecan::Status::kOk) continue;
        digest = frame_digest(f);
        escs.command(cmd.cmd, cmd.count, now_us);
      }
      port->sent.clear();
      s.command_digest.push_back(digest);
      plant.set_rotor_speeds(escs.output(now_us));
      plant.step_period();
    }
  }
  if (!s.episode_seeds.empty()) {
    s.config_line = "windhover-wcet-image";
    for (const std::string& t : image_args(episode_config(cfg, s, 0))) s.config_line += ' ' + t;
  }
  return s;
}

bool write_stream_file(const Stream& s, const std::string& path, std::string& error) {
  namespace wx = windhover::image::wcet;
  // Under a partial name, renamed when complete (output_file.hpp).
  const std::string partial = partial_name(path);
  std::FILE* f = std::fopen(partial.c_str(), "wb");
  if (f == nullptr) {
    error = "cannot write " + path;
    return false;
  }
  auto u32 = [f](std::uint32_t v) {
    const std::uint8_t b[4] = {static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(v >> 8),
                               static_cast<std::uint8_t>(v >> 16), static_cast<std::uint8_t>(v >> 24)};
    std::fwrite(b, 1, 4, f);
  };
  std::fwrite(wx::kStreamMagic, 1, 4, f);
  u32(wx::kStreamVersion);
  u32(static_cast<std::uint32_t>(s.trajectory));
  u32(static_cast<std::uint32_t>(s.estimator));
  u32(static_cast<std::uint32_t>(s.ticks.size()));
  u32(static_cast<std::uint32_t>(s.frames.size()));
  u32(static_cast<std::uint32_t>(s.episodes.size()));
  for (int v : {s.schedule.batch_units_per_tick, s.schedule.batch.accumulate_rows, s.schedule.batch.trial_rows,
                s.schedule.batch.factor_macs, s.schedule.online_trials_per_tick}) {
    u32(static_cast<std::uint32_t>(v));
  }
  u32(static_cast<std::uint32_t>(s.schedule.batch.tick_budget));  // WorkCosts: the defaults on both sides
  std::string tokens = s.config_line;
  while (tokens.size() % 4 != 0) tokens += ' ';
  u32(static_cast<std::uint32_t>(tokens.size()));
  for (std::uint64_t seed : s.episode_seeds) u32(static_cast<std::uint32_t>(seed));
  std::fwrite(tokens.data(), 1, tokens.size(), f);
  for (std::size_t k = 0; k < s.ticks.size(); ++k) {
    const StreamTick& t = s.ticks[k];
    u32((t.episode_start ? wx::kEpisodeStart : 0u) | t.count);
    u32(s.command_digest[k]);
    for (std::uint32_t i = t.first; i < t.first + t.count; ++i) {
      const hal::CanFrame& fr = s.frames[i];
      u32(fr.id | (fr.extended ? wx::kExtendedBit : 0u));
      u32(fr.len);
      std::fwrite(fr.data.data(), 1, 8, f);
    }
  }
  const bool ok = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok) {
    discard_file(partial, path);
    error = "write error on " + path;
    return false;
  }
  return publish_file(partial, path, error);
}

}  // namespace windhover::tools::wcet
