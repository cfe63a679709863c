// windhover-libm-probe: evaluates the libm functions the flight task calls (tanh, exp, sin,
// cos, asin, sqrt) on the Cortex-M7 image's C library (newlib) for arguments read from a host
// file, so that tools/scripts/wcet/libm_compare.py can set them bit for bit against the host's (glibc).
// Semihosting command line: "ARGS_FILE RESULTS_FILE"; ARGS_FILE holds little-endian doubles,
// RESULTS_FILE gets six doubles per argument in the order above.
#include <cmath>
#include <string_view>

#include "hal/board/mps2/board.hpp"

namespace sh = windhover::board::semihosting;

namespace {
constexpr std::size_t kMaxArgs = 40'000;
constexpr std::size_t kFunctions = 6;
double g_args[kMaxArgs];
double g_results[kMaxArgs * kFunctions];

int fail(std::string_view what) noexcept {
  sh::write("windhover-libm-probe: ");
  sh::write(what);
  sh::write("\n");
  return 2;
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
  for (std::size_t i = 0; i < n; ++i) {
    const double x = g_args[i];
    double* r = g_results + kFunctions * i;
    r[0] = std::tanh(x);
    r[1] = std::exp(x);
    r[2] = std::sin(x);
    r[3] = std::cos(x);
    r[4] = std::asin(std::tanh(x));  // an argument in [-1, 1]
    r[5] = std::sqrt(std::fabs(x));
  }
  if (!sh::write_file(results_path, g_results, static_cast<std::uint32_t>(n * kFunctions * sizeof(double)), what)) return fail(what);
  return 0;
}
