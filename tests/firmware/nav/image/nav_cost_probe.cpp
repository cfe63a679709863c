// windhover-nav-cost-probe (firmware-only builds): the EKF's stages timed on the Cortex-M7 image
// in QEMU, counted in instructions through the FPGAIO counter under -icount shift=7
// (instructions = ticks x 5/16, docs/timing.md). Run by tests/firmware/nav/nav_cost_m7.sh.
// The data are synthetic and self-consistent (a vehicle hovering while it turns at constant
// body rates), so every sample passes its gate and every fusion does its full work; the
// counts, not the estimates, are the point. Prints one line per stage:
//   STAGE CALLS TICKS WORST_CALL_TICKS
#include <cstdint>

#include "firmware/nav/ekf.hpp"
#include "hal/board/mps2/board.hpp"

namespace sh = windhover::board::semihosting;
namespace wb = windhover::board;
using namespace windhover;
using namespace windhover::nav;

namespace {

constexpr int kWarmup = 1000;
constexpr int kCalls = 200;
constexpr Real kDt = Real(0.01);
constexpr Real kG = Real(9.81);
const Vec3 kRate{Real(0.1), Real(-0.05), Real(0.3)};
const Vec3 kPos{Real(0), Real(0), Real(5)};

Ekf g_ekf;  // 13 KiB: static, not on the stack

struct Truth {
  Quat q{Real(1), Real(0), Real(0), Real(0)};
  std::uint64_t t_us = 0;
  ImuDelta step() {
    const Vec3 dangle = scale(kRate, kDt);
    const Quat mid = multiply(q, quat_exp(scale(dangle, Real(0.5))));
    const Vec3 dvel = scale(mul_transposed(rotation(mid), Vec3{Real(0), Real(0), kG}), kDt);
    q = normalized(multiply(q, quat_exp(dangle)));
    t_us += 10'000u;
    return {t_us, kDt, dangle, dvel};
  }
};

enum Stage { predict_output, predict, predict_h0, period_gnss, period_mocap, gnss, mocap, baro, mag, kStagesN };
const char* const kNames[kStagesN] = {"predict-output", "predict", "predict-h0", "period-gnss", "period-mocap",
                                      "gnss", "mocap", "baro", "mag"};

std::uint32_t g_worst = 0;  // the costliest single call of the last run [ticks]

std::uint32_t run(Stage stage) {
  g_worst = 0;
  const bool output_only = stage == predict_output;
  const bool horizon = stage == predict || stage == period_gnss || stage == period_mocap || output_only;
  const bool measure_predict = horizon || stage == predict_h0;
  EkfConfig cfg;
  cfg.delay_compensation = horizon;
  EkfInit init;
  init.pos_m = kPos;
  init.att_sigma_rad = Real(0.05);
  if (!g_ekf.init(cfg, init)) return 0;
  Truth truth;
  const Vec3 earth = cfg.earth_field;
  std::uint32_t ticks = 0;
  for (int k = 1; k <= kWarmup + 2 * kMaxHorizonPeriods + kCalls; ++k) {
    const ImuDelta d = truth.step();
    const int phase = k <= kWarmup ? 0 : (k <= kWarmup + 2 * kMaxHorizonPeriods ? 1 : 2);
    const bool measured = phase == 2;
    const std::uint64_t late_us = horizon ? static_cast<std::uint64_t>(cfg.horizon_periods) * 10'000u : 0u;
    const GnssSample gs{d.time_us - late_us, kPos, Vec3{}};
    const MagSample ms{d.time_us, mul_transposed(rotation(truth.q), earth)};
    const BaroSample bs{d.time_us, kPos[2]};
    const MocapSample mo{d.time_us, kPos, truth.q};
    std::uint32_t t0 = wb::fpga_counter();
    (void)g_ekf.predict_output(d);
    const auto count = [&] {
      const std::uint32_t t = wb::fpga_counter() - t0;
      ticks += t;
      if (t > g_worst) g_worst = t;
    };
    if (measured && output_only) count();
    g_ekf.update();
    if (measured && !measure_predict) t0 = wb::fpga_counter();
    const bool gnss_profile = phase == 0 || (measured && stage == period_gnss);
    if (gnss_profile || (measured && stage == mag)) (void)g_ekf.fuse_mag(ms);
    if ((gnss_profile && k % 2 == 0) || (measured && stage == baro)) (void)g_ekf.fuse_baro(bs);
    if ((gnss_profile && k % 20 == 0) || (measured && stage == gnss)) (void)g_ekf.fuse_gnss(gs);
    if (measured && (stage == mocap || stage == period_mocap)) (void)g_ekf.fuse_mocap(mo);
    if (measured && !output_only) count();
  }
  return ticks;
}

}  // namespace

extern "C" int app_main() {
  for (int s = 0; s < kStagesN; ++s) {
    const std::uint32_t ticks = run(static_cast<Stage>(s));
    sh::write(kNames[s]);
    sh::write(" ");
    sh::write_u64(kCalls);
    sh::write(" ");
    sh::write_u64(ticks);
    sh::write(" ");
    sh::write_u64(g_worst);
    sh::write(" fused");
    for (const SensorCounters& c : g_ekf.counters().sensor) {
      sh::write(" ");
      sh::write_u64(c.fused);
    }
    sh::write(" flags ");
    sh::write_u64(g_ekf.health().flags);
    sh::write("\n");
  }
  return 0;
}
