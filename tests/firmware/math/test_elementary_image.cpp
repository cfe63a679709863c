// The firmware's elementary functions on the Cortex-M image in QEMU against the host's, bit for
// bit: windhover-elementary-probe (tests/firmware/math/image) evaluates every function on a
// fixed, seeded sample of arguments (every domain of the flight code, the edges), the host the
// same library compiled for x86-64; one test per function, double and float. The probe also
// counts each function's instructions against newlib's (-icount shift=7: instructions = FPGAIO
// ticks x 5/16); the test prints that table (docs/floating-point.md, "Cost").
//
// Environment: WINDHOVER_ELEMENTARY_PROBE (the probe's ELF), WINDHOVER_QEMU (qemu-system-arm),
// WINDHOVER_BOARD (mps2-an500 for the Cortex-M7, mps2-an386 for the Cortex-M4F).
#include "firmware/math/elementary.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include <unistd.h>

namespace m = windhover::math;
namespace fs = std::filesystem;

namespace {

constexpr std::size_t kFunctions = 7;
constexpr const char* kNames[kFunctions] = {"exp", "expm1", "tanh", "sin", "cos", "asin", "acos"};

double own(std::size_t f, double x) {
  switch (f) {
    case 0: return m::exp(x);
    case 1: return m::expm1(x);
    case 2: return m::tanh(x);
    case 3: return m::sin(x);
    case 4: return m::cos(x);
    case 5: return m::asin(x);
    default: return m::acos(x);
  }
}
float own(std::size_t f, float x) {
  switch (f) {
    case 0: return m::exp(x);
    case 1: return m::expm1(x);
    case 2: return m::tanh(x);
    case 3: return m::sin(x);
    case 4: return m::cos(x);
    case 5: return m::asin(x);
    default: return m::acos(x);
  }
}

/// The fixed sample: seeded, 16 000 arguments over the flight code's domains and beyond, and
/// the edges.
std::vector<double> arguments() {
  std::vector<double> xs = {0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 0.975, -0.975,
                            std::numeric_limits<double>::denorm_min(), -std::numeric_limits<double>::denorm_min(),
                            std::numeric_limits<double>::min(), 0x1p-28, 0x1p-55, 22.0, -22.0, 709.78, -745.1,
                            710.0, -746.0, 1e300, -1e300, 1.6e6, 0x1p51, 3.141592653589793, 1.5707963267948966,
                            std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                            std::numeric_limits<double>::quiet_NaN()};
  std::mt19937_64 rng(26);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> wide(-8.0, 8.0);
  std::uniform_real_distribution<double> huge(-1e3, 1e3);
  std::uniform_real_distribution<double> mag(std::log(1e-30), std::log(40.0));
  while (xs.size() < 16'000) {
    xs.push_back(unit(rng));
    xs.push_back(wide(rng));
    xs.push_back(huge(rng));
    xs.push_back(std::exp(mag(rng)) * ((rng() & 1U) != 0 ? -1.0 : 1.0));
  }
  return xs;
}

struct ProbeRun {
  std::vector<double> args;
  std::vector<unsigned char> results;
  std::string error;
};

const ProbeRun& probe() {
  static const ProbeRun run = [] {
    ProbeRun r;
    r.args = arguments();
    const char* elf = std::getenv("WINDHOVER_ELEMENTARY_PROBE");
    const char* qemu = std::getenv("WINDHOVER_QEMU");
    const char* board = std::getenv("WINDHOVER_BOARD");
    if (elf == nullptr || qemu == nullptr) {
      r.error = "set WINDHOVER_ELEMENTARY_PROBE and WINDHOVER_QEMU (CTest does)";
      return r;
    }
    if (!fs::exists(elf)) {
      r.error = std::string(elf) + " missing: cmake --build --preset cortex-m7 --target windhover-elementary-probe";
      return r;
    }
    const fs::path dir = fs::temp_directory_path() / ("windhover-elementary-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    {
      std::ofstream f(dir / "args.bin", std::ios::binary);
      f.write(reinterpret_cast<const char*>(r.args.data()),
              static_cast<std::streamsize>(r.args.size() * sizeof(double)));
    }
    const std::string cmd = "cd '" + dir.string() + "' && '" + qemu + "' -M " + (board ? board : "mps2-an500") +
                            " -nographic -monitor none -serial none -icount shift=7,sleep=off"
                            " -semihosting-config 'enable=on,target=native,arg=args.bin results.bin' -kernel '" +
                            elf + "' > qemu.log 2>&1";
    const int rc = std::system(cmd.c_str());
    std::ifstream f(dir / "results.bin", std::ios::binary);
    r.results.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
    if (rc != 0) {
      std::ifstream log(dir / "qemu.log");
      r.error = "the probe failed (" + std::to_string(rc) + "): " +
                std::string(std::istreambuf_iterator<char>(log), std::istreambuf_iterator<char>());
    }
    fs::remove_all(dir);
    return r;
  }();
  return run;
}

constexpr std::size_t kRecord = kFunctions * (sizeof(double) + sizeof(float));

template <class T>
T image_result(const ProbeRun& r, std::size_t i, std::size_t f) {
  T v;
  const std::size_t off = i * kRecord + (std::is_same_v<T, double> ? f * sizeof(double)
                                                                   : kFunctions * sizeof(double) + f * sizeof(float));
  std::memcpy(&v, r.results.data() + off, sizeof v);
  return v;
}

template <class T>
void expect_bit_for_bit(std::size_t f) {
  const ProbeRun& r = probe();
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_GE(r.results.size(), r.args.size() * kRecord) << "short results file";
  std::size_t equal = 0;
  std::size_t shown = 0;
  for (std::size_t i = 0; i < r.args.size(); ++i) {
    const T x = static_cast<T>(r.args[i]);
    const T host = own(f, x);
    const T image = image_result<T>(r, i, f);
    if (std::memcmp(&host, &image, sizeof host) == 0) {
      ++equal;
    } else if (shown++ < 5) {
      ADD_FAILURE() << kNames[f] << "(" << std::hexfloat << x << "): host " << host << ", image " << image;
    }
  }
  std::printf("%s (%s): %zu of %zu results bit for bit equal\n", kNames[f],
              std::is_same_v<T, double> ? "double" : "float", equal, r.args.size());
  EXPECT_EQ(equal, r.args.size());
}

TEST(ElementaryImage, Exp) { expect_bit_for_bit<double>(0); expect_bit_for_bit<float>(0); }
TEST(ElementaryImage, Expm1) { expect_bit_for_bit<double>(1); expect_bit_for_bit<float>(1); }
TEST(ElementaryImage, Tanh) { expect_bit_for_bit<double>(2); expect_bit_for_bit<float>(2); }
TEST(ElementaryImage, Sin) { expect_bit_for_bit<double>(3); expect_bit_for_bit<float>(3); }
TEST(ElementaryImage, Cos) { expect_bit_for_bit<double>(4); expect_bit_for_bit<float>(4); }
TEST(ElementaryImage, Asin) { expect_bit_for_bit<double>(5); expect_bit_for_bit<float>(5); }
TEST(ElementaryImage, Acos) { expect_bit_for_bit<double>(6); expect_bit_for_bit<float>(6); }

TEST(ElementaryImage, CostAgainstNewlib) {
  const ProbeRun& r = probe();
  ASSERT_TRUE(r.error.empty()) << r.error;
  const std::size_t n = r.args.size();
  const std::size_t off = n * kRecord;
  ASSERT_EQ(r.results.size(), off + (kFunctions * 4 + 1) * sizeof(std::uint64_t));
  std::uint64_t c[kFunctions * 4 + 1];
  std::memcpy(c, r.results.data() + off, sizeof c);
  const auto per_call = [&](std::uint64_t ticks) {
    // instructions = ticks x 5/16; less the loop's own cost (a call of an empty function)
    return (static_cast<double>(ticks) - static_cast<double>(c[kFunctions * 4])) * 5.0 / 16.0 /
           static_cast<double>(n);
  };
  std::printf("| function | own, double | newlib, double | own, float | newlib, float |\n|---|---:|---:|---:|---:|\n");
  for (std::size_t f = 0; f < kFunctions; ++f) {
    std::printf("| %s | %.0f | %.0f | %.0f | %.0f |\n", kNames[f], per_call(c[4 * f]), per_call(c[4 * f + 1]),
                per_call(c[4 * f + 2]), per_call(c[4 * f + 3]));
    EXPECT_GT(c[4 * f], c[kFunctions * 4]) << "the probe timed nothing for " << kNames[f];
  }
}

}  // namespace
