// The plant's sensor models on the bus (sitl/sensor_node.hpp): under a profile with sensors the
// plant sends RawIMU, Fix2, StaticPressure, MagneticFieldStrength2 and the mocap frames, each
// decoding back to what SensorSuite::output() held; under ideal it sends the snapshot only.
#include "sitl/sensor_node.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <optional>

#include "firmware/can/mocap_frames.hpp"
#include "firmware/can/sensor_messages.hpp"
#include "firmware/can/transfer.hpp"
#include "hal/mem/memory_bus.hpp"
#include "hal/mem/sim_clock.hpp"
#include "sitl/plant_node.hpp"
#include "sitl/wind.hpp"

using namespace windhover;

namespace {

struct Seen {
  int imu = 0, gnss = 0, baro = 0, mag = 0, mocap = 0, snapshot_frames = 0, other = 0;
};

struct Rig {
  explicit Rig(sitl::SensorProfile profile) {
    cfg.sensors = sitl::sensor_profile_params(profile);
    plant.emplace(cfg, air);
    node.emplace(*plant, *plant_port, false);
  }
  hal::SimClock clock;
  hal::MemoryBus bus{clock};
  hal::MemoryBus::Port* plant_port = bus.attach();
  hal::MemoryBus::Port* fc_port = bus.attach();
  sitl::CalmAir air;
  sitl::PlantConfig cfg;
  std::optional<sitl::Plant> plant;
  std::optional<sitl::PlantNode> node;
  can::dronecan::Reassembler<4, can::dronecan::kSensorMaxPayload> rx{can::dronecan::kSensorDataTypes};
  can::MocapReceiver mocap_rx;

  /// Hover thrust so that the vehicle moves a little; one period; what the bus carried.
  Seen tick(const std::function<void(const sitl::SensorOutput&, const can::dronecan::RxTransfer*,
                                     const can::MocapFrameSample*)>& check) {
    node->publish();
    Seen seen;
    hal::ReceivedFrame f;
    while (fc_port->receive(f)) {
      if (mocap_rx.on_frame(f) != can::RxStatus::kUnknownId) {
        can::MocapFrameSample m;
        if (mocap_rx.take(m)) {
          ++seen.mocap;
          check(plant->sensors().output(), nullptr, &m);
        }
        continue;
      }
      if (!f.frame.extended) {
        ++seen.snapshot_frames;
        continue;
      }
      const auto out = rx.push(f);
      if (out == can::dronecan::RxOutcome::kTransferComplete) {
        const auto& t = rx.transfer();
        if (t.data_type_id == can::dronecan::kRawImuType.id) ++seen.imu;
        if (t.data_type_id == can::dronecan::kFix2Type.id) ++seen.gnss;
        if (t.data_type_id == can::dronecan::kStaticPressureType.id) ++seen.baro;
        if (t.data_type_id == can::dronecan::kMagneticFieldStrength2Type.id) ++seen.mag;
        check(plant->sensors().output(), &t, nullptr);
      } else if (out != can::dronecan::RxOutcome::kInProgress) {
        ++seen.other;
      }
    }
    plant->set_rotor_speeds({400.0, 400.0, 400.0, 400.0});
    plant->step_period();
    clock.set_us(clock.now_us() + 10'000);
    return seen;
  }
};

}  // namespace

TEST(SensorNode, GnssProfileSendsTheStandardMessagesAtTheirRates) {
  Rig r(sitl::SensorProfile::kGnss);
  Seen total;
  int checked_fix = 0;
  for (int k = 0; k < 100; ++k) {
    const Seen s = r.tick([&](const sitl::SensorOutput& o, const can::dronecan::RxTransfer* t,
                              const can::MocapFrameSample*) {
      ASSERT_NE(t, nullptr);
      namespace dc = can::dronecan;
      dc::RawImu imu;
      dc::Fix2 fix;
      dc::StaticPressure p;
      dc::MagneticFieldStrength2 mag;
      if (dc::decode_transfer(*t, imu)) {
        EXPECT_EQ(imu.timestamp_usec, static_cast<std::uint64_t>(std::llround(o.imu.t_valid_s * 1e6)));
        EXPECT_FLOAT_EQ(imu.integration_interval_s, static_cast<float>(o.imu.interval_s));
        for (std::size_t i = 0; i < 3; ++i) {
          EXPECT_EQ(imu.rate_gyro_integral_rad[i], static_cast<float>(o.imu.delta_angle_rad[i]));
          EXPECT_EQ(imu.accelerometer_integral_mps[i], static_cast<float>(o.imu.delta_velocity_mps[i]));
        }
      } else if (dc::decode_transfer(*t, fix)) {
        EXPECT_EQ(fix.timestamp_usec, static_cast<std::uint64_t>(std::llround(o.gnss.t_valid_s * 1e6)));
        const sitl::Geodetic g = sitl::to_geodetic(o.gnss.pos_m, can::GeodeticOrigin{});
        EXPECT_NEAR(static_cast<double>(fix.latitude_deg_1e8) * 1e-8, g.latitude_deg, 0.6e-8);
        EXPECT_NEAR(static_cast<double>(fix.longitude_deg_1e8) * 1e-8, g.longitude_deg, 0.6e-8);
        EXPECT_NEAR(fix.height_msl_mm * 1e-3, g.height_m, 0.6e-3);
        EXPECT_FLOAT_EQ(fix.ned_velocity_mps[0], static_cast<float>(o.gnss.vel_mps[1]));
        EXPECT_FLOAT_EQ(fix.ned_velocity_mps[1], static_cast<float>(o.gnss.vel_mps[0]));
        EXPECT_FLOAT_EQ(fix.ned_velocity_mps[2], static_cast<float>(-o.gnss.vel_mps[2]));
        EXPECT_EQ(fix.status, 3);
        ++checked_fix;
      } else if (dc::decode_transfer(*t, p)) {
        EXPECT_EQ(p.static_pressure_pa, static_cast<float>(o.baro.pressure_pa));
      } else if (dc::decode_transfer(*t, mag)) {
        for (std::size_t i = 0; i < 3; ++i) {
          EXPECT_NEAR(mag.magnetic_field_ga[i], o.mag.field_gauss[i], 5e-4);  // float16
        }
      } else {
        ADD_FAILURE() << "undecodable transfer of type " << t->data_type_id;
      }
    });
    EXPECT_EQ(s.snapshot_frames, 0) << "no perfect-state snapshot under a sensor profile";
    EXPECT_EQ(s.other, 0);
    total.imu += s.imu;
    total.gnss += s.gnss;
    total.baro += s.baro;
    total.mag += s.mag;
  }
  // Tick 0 has no output yet; 5 Hz GNSS with 120 ms latency, 50 Hz baro, 100 Hz mag.
  EXPECT_EQ(total.imu, 99);
  EXPECT_GE(total.gnss, 3);
  EXPECT_LE(total.gnss, 5);
  EXPECT_EQ(checked_fix, total.gnss);
  EXPECT_GE(total.baro, 48);
  EXPECT_GE(total.mag, 98);
  EXPECT_EQ(r.node->sensor_counters().encode_failures, 0u);
}

TEST(SensorNode, MocapProfileSendsRawImuAndTheMocapFrames) {
  Rig r(sitl::SensorProfile::kMocap);
  int mocap = 0, imu = 0;
  for (int k = 0; k < 50; ++k) {
    const Seen s = r.tick([&](const sitl::SensorOutput& o, const can::dronecan::RxTransfer*,
                              const can::MocapFrameSample* m) {
      if (m == nullptr) return;
      for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(m->pos_m[i], o.mocap.pos_m[i], 0.5e-4);
      for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(m->quat_wxyz[i], o.mocap.quat_wxyz[i], 0.5e-6);
      EXPECT_EQ(m->valid_tick, static_cast<std::uint32_t>(std::llround(o.mocap.t_valid_s / 0.01)));
      EXPECT_EQ(m->valid_tick + 1, o.tick) << "one period of latency";
    });
    EXPECT_EQ(s.snapshot_frames, 0);
    EXPECT_EQ(s.gnss + s.baro + s.mag, 0);
    mocap += s.mocap;
    imu += s.imu;
  }
  EXPECT_EQ(imu, 49);
  EXPECT_EQ(mocap, 49);
}

TEST(SensorNode, IdealProfileSendsTheSnapshotOnly) {
  Rig r(sitl::SensorProfile::kIdeal);
  for (int k = 0; k < 5; ++k) {
    const Seen s = r.tick([](const sitl::SensorOutput&, const can::dronecan::RxTransfer*,
                             const can::MocapFrameSample*) { ADD_FAILURE() << "a sensor message"; });
    EXPECT_EQ(s.snapshot_frames, static_cast<int>(can::kSensorFrameCount));
  }
  EXPECT_EQ(r.node->sensor_counters().frames, 0u);
}
