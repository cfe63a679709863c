// windhover-elementary-probe: the firmware's elementary functions (firmware/math/elementary.hpp)
// evaluated on the image for arguments read from a host file, so that the host test
// (tests/firmware/math/test_elementary_image.cpp) can set them bit for bit against the host's;
// and, with QEMU's -icount shift=7, what each costs in instructions next to newlib's.
// Semihosting command line: "ARGS_FILE RESULTS_FILE". ARGS_FILE: little-endian doubles x_i.
// RESULTS_FILE: per argument kFunctions doubles f(x_i), then kFunctions floats f(float(x_i)),
// in the order exp, expm1, tanh, sin, cos, asin, acos; then the cost record: kFunctions x 4
// uint64 FPGAIO counter ticks over every argument (own double, newlib double, own float,
// newlib float; asin and acos on tanh(x_i)), then the ticks of the empty loop.
#include <cmath>
#include <cstdint>
#include <string_view>

#include "firmware/math/elementary.hpp"
#include "hal/board/mps2/board.hpp"

namespace sh = windhover::board::semihosting;
namespace wb = windhover::board;
namespace m = windhover::math;

namespace {
constexpr std::size_t kMaxArgs = 20'000;
constexpr std::size_t kFunctions = 7;
constexpr std::size_t kRecord = kFunctions * (sizeof(double) + sizeof(float));
double g_args[kMaxArgs];
double g_unit[kMaxArgs];  // tanh(x_i): arguments in [-1, 1] for asin and acos
float g_fargs[kMaxArgs];
float g_funit[kMaxArgs];
unsigned char g_results[kMaxArgs * kRecord];
std::uint64_t g_cost[kFunctions * 4 + 1];
volatile double g_sink;
volatile float g_fsink;

int fail(std::string_view what) noexcept {
  sh::write("windhover-elementary-probe: ");
  sh::write(what);
  sh::write("\n");
  return 2;
}

template <class T>
void put(unsigned char*& p, T v) noexcept {
  __builtin_memcpy(p, &v, sizeof v);
  p += sizeof v;
}

[[gnu::noinline]] double identity(double x) noexcept { return x; }

template <class T, class F>
std::uint64_t cost(const T* xs, std::size_t n, F f, volatile T& sink) noexcept {
  const std::uint32_t t0 = wb::fpga_counter();
  for (std::size_t i = 0; i < n; ++i) sink = f(xs[i]);
  return wb::fpga_counter() - t0;
}
}  // namespace

extern "C" int app_main() {
  const char* args_path = nullptr;
  const char* results_path = nullptr;
  if (!sh::command_line_paths(args_path, results_path)) return fail("usage: ARGS_FILE RESULTS_FILE");
  const char* what = nullptr;
  const std::uint32_t len = sh::read_file(args_path, g_args, sizeof g_args, 8, what);
  if (len == 0) return fail(what);
  const std::size_t n = len / 8;
  unsigned char* p = g_results;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = g_args[i];
    const float xf = static_cast<float>(x);
    put(p, m::exp(x));
    put(p, m::expm1(x));
    put(p, m::tanh(x));
    put(p, m::sin(x));
    put(p, m::cos(x));
    put(p, m::asin(x));
    put(p, m::acos(x));
    put(p, m::exp(xf));
    put(p, m::expm1(xf));
    put(p, m::tanh(xf));
    put(p, m::sin(xf));
    put(p, m::cos(xf));
    put(p, m::asin(xf));
    put(p, m::acos(xf));
    g_unit[i] = m::tanh(x);
    g_fargs[i] = xf;
    g_funit[i] = static_cast<float>(g_unit[i]);
  }
  std::uint64_t* c = g_cost;
  const double* u = g_unit;
  const float* fu = g_funit;
  const float* fx = g_fargs;
  // own double, newlib double, own float, newlib float
  *c++ = cost(g_args, n, [](double x) { return m::exp(x); }, g_sink);
  *c++ = cost(g_args, n, [](double x) { return std::exp(x); }, g_sink);
  *c++ = cost(fx, n, [](float x) { return m::exp(x); }, g_fsink);
  *c++ = cost(fx, n, [](float x) { return std::exp(x); }, g_fsink);
  *c++ = cost(g_args, n, [](double x) { return m::expm1(x); }, g_sink);
  *c++ = cost(g_args, n, [](double x) { return std::expm1(x); }, g_sink);
  *c++ = cost(fx, n, [](float x) { return m::expm1(x); }, g_fsink);
  *c++ = cost(fx, n, [](float x) { return std::expm1(x); }, g_fsink);
  *c++ = cost(g_args, n, [](double x) { return m::tanh(x); }, g_sink);
  *c++ = cost(g_args, n, [](double x) { return std::tanh(x); }, g_sink);
  *c++ = cost(fx, n, [](float x) { return m::tanh(x); }, g_fsink);
  *c++ = cost(fx, n, [](float x) { return std::tanh(x); }, g_fsink);
  *c++ = cost(g_args, n, [](double x) { return m::sin(x); }, g_sink);
  *c++ = cost(g_args, n, [](double x) { return std::sin(x); }, g_sink);
  *c++ = cost(fx, n, [](float x) { return m::sin(x); }, g_fsink);
  *c++ = cost(fx, n, [](float x) { return std::sin(x); }, g_fsink);
  *c++ = cost(g_args, n, [](double x) { return m::cos(x); }, g_sink);
  *c++ = cost(g_args, n, [](double x) { return std::cos(x); }, g_sink);
  *c++ = cost(fx, n, [](float x) { return m::cos(x); }, g_fsink);
  *c++ = cost(fx, n, [](float x) { return std::cos(x); }, g_fsink);
  *c++ = cost(u, n, [](double x) { return m::asin(x); }, g_sink);
  *c++ = cost(u, n, [](double x) { return std::asin(x); }, g_sink);
  *c++ = cost(fu, n, [](float x) { return m::asin(x); }, g_fsink);
  *c++ = cost(fu, n, [](float x) { return std::asin(x); }, g_fsink);
  *c++ = cost(u, n, [](double x) { return m::acos(x); }, g_sink);
  *c++ = cost(u, n, [](double x) { return std::acos(x); }, g_sink);
  *c++ = cost(fu, n, [](float x) { return m::acos(x); }, g_fsink);
  *c++ = cost(fu, n, [](float x) { return std::acos(x); }, g_fsink);
  *c++ = cost(g_args, n, [](double x) { return identity(x); }, g_sink);
  for (std::uint64_t v : g_cost) put(p, v);
  if (!sh::write_file(results_path, g_results, static_cast<std::uint32_t>(p - g_results), what)) return fail(what);
  return 0;
}
