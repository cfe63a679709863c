// libFuzzer target: the payload decoders of the four DroneCAN sensor messages
// (firmware/can/sensor_messages.hpp) on any bytes, as a reassembled transfer hands them over.
//
// Input: byte 0 picks the message type, the rest is the payload (up to the type's maximum;
// longer inputs are cut there, and also tried whole to see them refused).
//
// Properties:
//  - a decoder writes its output only on kOk, and accepts only the payload lengths its DSDL
//    definition allows (RawIMU 47 + 2n, n <= 36; MagneticFieldStrength2 7 + 2n, n <= 9;
//    StaticPressure 6; Fix2 50 + 2n [+ 27 + 2m]) and nothing beyond the maximum;
//  - an accepted payload encodes back to the same number of bytes, and decode -> encode is
//    idempotent after one pass (the first pass may only clear void bits and make float16 NaNs
//    0x7FFF): encode(decode(encode(decode(p)))) == encode(decode(p)).
#include <array>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "firmware/can/sensor_messages.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace dc = windhover::can::dronecan;

namespace {

template <class Msg>
void check(std::span<const std::uint8_t> p, Msg sentinel) {
  constexpr std::size_t kMax = dc::MessageTraits<Msg>::kType.max_payload;
  Msg m = sentinel;
  const dc::MsgStatus s = dc::decode_payload(p, m);
  if (s != dc::MsgStatus::kOk) {
    FUZZ_CHECK(s == dc::MsgStatus::kBadLength);
    FUZZ_CHECK(m == sentinel);  // untouched (the sentinel holds no NaN)
    return;
  }
  FUZZ_CHECK(p.size() <= kMax);
  std::array<std::uint8_t, kMax> once{};
  const dc::PayloadResult r1 = dc::encode_payload(m, once);
  FUZZ_CHECK(r1.status == dc::MsgStatus::kOk);
  FUZZ_CHECK(r1.bytes == p.size());
  Msg again;
  FUZZ_CHECK(dc::decode_payload(std::span<const std::uint8_t>(once.data(), r1.bytes), again) ==
             dc::MsgStatus::kOk);
  std::array<std::uint8_t, kMax> twice{};
  const dc::PayloadResult r2 = dc::encode_payload(again, twice);
  FUZZ_CHECK(r2.status == dc::MsgStatus::kOk && r2.bytes == r1.bytes);
  FUZZ_CHECK(std::memcmp(once.data(), twice.data(), r1.bytes) == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t which = data[0] % 4u;
  const std::span<const std::uint8_t> all(data + 1, size - 1);
  const std::size_t max = dc::kSensorDataTypes[which].max_payload;
  const std::span<const std::uint8_t> cut = all.first(all.size() < max ? all.size() : max);
  for (const std::span<const std::uint8_t> p : {cut, all}) {
    switch (which) {
      case 0: {
        dc::RawImu s;
        s.timestamp_usec = 0x1234;
        s.covariance.len = 99;  // not a value a decoder writes
        check(p, s);
        if (p.size() >= 47 && p.size() <= 119 && (p.size() - 47) % 2 == 0) {
          dc::RawImu m;
          FUZZ_CHECK(dc::decode_payload(p, m) == dc::MsgStatus::kOk);
        }
        break;
      }
      case 1: {
        dc::Fix2 s;
        s.sats_used = 99;
        check(p, s);
        break;
      }
      case 2: {
        dc::StaticPressure s{1.0f, 2.0f};
        check(p, s);
        dc::StaticPressure m;
        FUZZ_CHECK((dc::decode_payload(p, m) == dc::MsgStatus::kOk) == (p.size() == 6));
        break;
      }
      default: {
        dc::MagneticFieldStrength2 s;
        s.sensor_id = 77;
        s.covariance.len = 99;
        check(p, s);
        dc::MagneticFieldStrength2 m;
        const bool valid = p.size() >= 7 && p.size() <= 25 && (p.size() - 7) % 2 == 0;
        FUZZ_CHECK((dc::decode_payload(p, m) == dc::MsgStatus::kOk) == valid);
        break;
      }
    }
  }
  return 0;
}
