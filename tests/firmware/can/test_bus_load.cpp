// The bus load the DroneCAN sensor messages of issue 22 add on classic CAN at 1 Mbit/s with
// worst-case bit stuffing, from the frames the encoder actually produces. Prints the table of
// docs/can-protocol.md ("Bus load"):
//   build/tests/firmware/can/windhover_can_multiframe_tests --gtest_filter='DroneCanBusLoad.*'
//
// Frame length with worst-case stuffing (Davis, Burns, Bril, Lukkien, "Controller Area Network
// (CAN) schedulability analysis: refuted, revisited and revised", 2007): for n data bytes,
// g + 8n + 13 + floor((g + 8n - 1) / 4) bits, g = 34 (11-bit ID) or 54 (29-bit ID): the
// g + 8n bits from start of frame to the end of the CRC may carry a stuff bit every 4 bits
// after the first, the 13 bits of CRC delimiter, ACK, end of frame and intermission never.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "firmware/can/sensor_messages.hpp"
#include "tests/firmware/can/dronecan_reference.hpp"

namespace dc = windhover::can::dronecan;
namespace ref = windhover::can::dronecan::reference;
using windhover::hal::CanFrame;

namespace {

constexpr unsigned worst_case_bits(unsigned data_bytes, bool extended) {
  const unsigned g = extended ? 54u : 34u;
  return g + 8u * data_bytes + 13u + (g + 8u * data_bytes - 1u) / 4u;
}

constexpr double kBitRate = 1e6;  // [bit/s]

struct Row {
  std::string name;
  std::size_t payload = 0;
  std::size_t frames = 0;
  unsigned bits = 0;  // per transfer
  double rate_hz = 0;
  [[nodiscard]] double load() const { return bits * rate_hz / kBitRate; }
};

template <class Msg>
Row row(const std::string& name, const Msg& m, double rate_hz) {
  std::array<CanFrame, dc::kMaxFrames<Msg>> frames{};
  dc::TransferId tid;
  const dc::TxResult tx = dc::encode_frames(m, 16, 42, tid, frames);
  EXPECT_EQ(tx.status, dc::TxStatus::kOk);
  std::array<std::uint8_t, dc::MessageTraits<Msg>::kType.max_payload> buf{};
  Row r{name, dc::encode_payload(m, buf).bytes, tx.frames, 0, rate_hz};
  for (std::size_t i = 0; i < tx.frames; ++i) r.bits += worst_case_bits(frames[i].len, true);
  return r;
}

dc::RawImu imu_with_covariance(std::uint8_t n) {
  dc::RawImu m = ref::raw_imu(false);
  m.covariance.len = n;
  return m;
}

dc::Fix2 fix2_sized(std::uint8_t covariance, bool ecef, std::uint8_t ecef_covariance) {
  dc::Fix2 m = ref::fix2(ecef);
  m.covariance.len = covariance;
  if (ecef) m.ecef_position_velocity.data[0].covariance.len = ecef_covariance;
  return m;
}

dc::MagneticFieldStrength2 mag_with_covariance(std::uint8_t n) {
  dc::MagneticFieldStrength2 m = ref::mag(false);
  m.covariance.len = n;
  return m;
}

}  // namespace

TEST(DroneCanBusLoad, WorstCaseFrameLengths) {
  // Davis et al. 2007: 135 bits for 8 bytes with an 11-bit ID, 160 with a 29-bit ID.
  EXPECT_EQ(worst_case_bits(8, false), 135u);
  EXPECT_EQ(worst_case_bits(8, true), 160u);
  EXPECT_EQ(worst_case_bits(0, true), 80u);
  EXPECT_EQ(worst_case_bits(1, true), 90u);
}

TEST(DroneCanBusLoad, PrintsTheTableOfDocs) {
  const std::vector<Row> rows{
      row("RawIMU, no covariance", imu_with_covariance(0), 100),
      row("RawIMU, 6 variances", imu_with_covariance(6), 100),
      row("RawIMU, full 6x6 covariance", imu_with_covariance(36), 100),
      row("Fix2, no covariance, no ECEF", fix2_sized(0, false, 0), 5),
      row("Fix2, no covariance, no ECEF", fix2_sized(0, false, 0), 10),
      row("Fix2, 6 variances, no ECEF", fix2_sized(6, false, 0), 10),
      row("Fix2, full covariance and ECEF", fix2_sized(36, true, 36), 10),
      row("StaticPressure", ref::static_pressure(), 50),
      row("MagneticFieldStrength2, no covariance", mag_with_covariance(0), 100),
      row("MagneticFieldStrength2, 3 variances", mag_with_covariance(3), 100),
      row("MagneticFieldStrength2, full 3x3 covariance", mag_with_covariance(9), 100),
  };
  // Frame counts from the DSDL sizes: 7 + 2 per 7 bytes of covariance, and so on.
  EXPECT_EQ(rows[0].frames, 7u);
  EXPECT_EQ(rows[2].frames, 18u);
  EXPECT_EQ(rows[3].frames, 8u);
  EXPECT_EQ(rows[6].frames, 32u);
  EXPECT_EQ(rows[7].frames, 1u);
  EXPECT_EQ(rows[8].frames, 1u);
  EXPECT_EQ(rows[10].frames, 4u);

  std::printf(
      "| message | payload [B] | frames | bits per transfer | rate [Hz] | load [kbit/s] | share of "
      "1 Mbit/s |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    std::printf("| %s | %zu | %zu | %u | %g | %.1f | %.2f %% |\n", r.name.c_str(), r.payload,
                r.frames, r.bits, r.rate_hz, r.load() * kBitRate / 1e3, 100.0 * r.load());
  }
  // The sets a `gnss` profile would put on the bus: IMU 100 Hz, GNSS 10 Hz, baro 50 Hz, mag
  // 100 Hz, smallest and largest encodings; and today's snapshot for comparison (8 frames of
  // 8 bytes with 11-bit IDs at 100 Hz, firmware/can/sensor_frames.hpp).
  const double smallest = rows[0].load() + rows[4].load() + rows[7].load() + rows[8].load();
  const double diagonal = rows[1].load() + rows[5].load() + rows[7].load() + rows[9].load();
  const double largest = rows[2].load() + rows[6].load() + rows[7].load() + rows[10].load();
  const double snapshot = 8.0 * worst_case_bits(8, false) * 100.0 / kBitRate;
  std::printf("\n| set | load [kbit/s] | share of 1 Mbit/s |\n|---|---|---|\n");
  std::printf("| IMU + GNSS 10 Hz + baro + mag, no covariances | %.1f | %.2f %% |\n",
              smallest * 1e3, 100.0 * smallest);
  std::printf("| the same with diagonal variances (6, 6, -, 3) | %.1f | %.2f %% |\n",
              diagonal * 1e3, 100.0 * diagonal);
  std::printf("| the same with full covariances and ECEF | %.1f | %.2f %% |\n", largest * 1e3,
              100.0 * largest);
  std::printf("| today's sensor snapshot (0x100..0x107, 100 Hz) | %.1f | %.2f %% |\n",
              snapshot * 1e3, 100.0 * snapshot);
  EXPECT_LT(largest, 1.0);
  EXPECT_LT(smallest, diagonal);
  EXPECT_LT(diagonal, largest);
}
