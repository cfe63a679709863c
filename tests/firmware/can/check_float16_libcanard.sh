#!/usr/bin/env bash
# Compares firmware/can/dsdl_bits.cpp's float16 conversions with libcanard's, exhaustively:
# every float32 pattern that is neither NaN nor beyond +-65504 (the ones where both apply the
# same rule; dsdl_bits.hpp saturates beyond, libcanard gives Inf) encoded by both, every one of
# the 65536 binary16 patterns decoded by both, bit for bit. Takes about a minute.
#   tests/firmware/can/check_float16_libcanard.sh LIBCANARD_CHECKOUT   (github.com/dronecan/libcanard)
# Prints the counts; exit 1 if any value differs.
set -euo pipefail
canard="${1:?usage: $0 LIBCANARD_CHECKOUT}"
root="$(cd "$(dirname "$0")/../../.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cat >"$work/compare.cpp" <<'CPP'
#include <cstdint>
#include <cstdio>
#include <cstring>
#include "firmware/can/dsdl_bits.hpp"
extern "C" std::uint16_t canardConvertNativeFloatToFloat16(float);
extern "C" float canardConvertFloat16ToNativeFloat(std::uint16_t);
int main() {
  namespace dc = windhover::can::dronecan;
  unsigned long long n = 0, bad = 0;
  for (std::uint64_t b = 0; b <= 0xFFFFFFFFull; ++b) {
    const auto u = static_cast<std::uint32_t>(b);
    float f;
    std::memcpy(&f, &u, 4);
    if (f != f || f > 65504.0f || f < -65504.0f) continue;
    ++n;
    if (dc::float_to_float16(f) != canardConvertNativeFloatToFloat16(f)) ++bad;
  }
  unsigned bad16 = 0;
  for (std::uint32_t h = 0; h < 65536; ++h) {
    const float x = dc::float16_to_float(static_cast<std::uint16_t>(h));
    const float y = canardConvertFloat16ToNativeFloat(static_cast<std::uint16_t>(h));
    if (std::memcmp(&x, &y, 4) != 0) ++bad16;
  }
  std::printf("encode: %llu floats, %llu differ; decode: 65536 halves, %u differ\n", n, bad, bad16);
  return bad == 0 && bad16 == 0 ? 0 : 1;
}
CPP
gcc -O2 -std=c99 -c "$canard/canard.c" -I"$canard" -o "$work/canard.o"
g++ -O2 -std=c++20 -I"$root" "$work/compare.cpp" "$root/firmware/can/dsdl_bits.cpp" "$work/canard.o" \
  -o "$work/compare"
"$work/compare"
