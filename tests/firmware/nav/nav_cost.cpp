// Instruction counts of the EKF's stages on the host, under callgrind:
//   tests/firmware/nav/nav_cost.sh build      (runs this program once per stage)
// With one argument, the stage, it warms a filter up on the truth of truth.hpp (gnss profile,
// 20 s) and then runs that stage kCalls times (once per period) with callgrind's instrumentation on around the
// calls only (valgrind --instr-atstart=no), so the total Ir / kCalls is one call's cost.
// Without valgrind the client requests do nothing and the program just runs.
#include <valgrind/callgrind.h>

#include <cstdio>
#include <cstring>

#include "firmware/nav/ekf.hpp"
#include "tests/firmware/nav/nav_sim.hpp"
#include "tests/firmware/nav/truth.hpp"

namespace {

using namespace windhover::nav;
using namespace windhover::nav::test;

constexpr int kCalls = 200;

bool is(const char* a, const char* b) { return std::strcmp(a, b) == 0; }

// Stages: predict-output (predict_output() alone: the part before the command), predict (delayed
// horizon, nothing due), predict-h0 (no horizon), period-gnss (predict
// and the period's fusions of the gnss profile: mag every period, baro every 2nd, GNSS every
// 20th, fused on the horizon), period-mocap (predict and a mocap pose every period), and one
// fusion alone, fused at once (no horizon): gnss, mocap, baro, mag.
int run(const char* stage) {
  const bool period = is(stage, "period-gnss") || is(stage, "period-mocap");
  const bool output_only = is(stage, "predict-output");
  const bool horizon = period || is(stage, "predict") || output_only;
  const bool measure_predict = period || is(stage, "predict") || is(stage, "predict-h0");
  EkfConfig cfg = config_for(TruthNoise{}, horizon);
  Ekf ekf;
  EkfInit init;
  const Kinematics k0 = kinematics(0);
  init.att = to_quat(k0.att);
  init.vel_mps = to_vec3(k0.vel);
  init.pos_m = to_vec3(k0.pos);
  if (!ekf.init(cfg, init)) return 1;
  Truth truth(11, TruthNoise{});
  int k = 0;
  // phase 0: warm-up with the gnss profile; 1: settle (predict only); 2: measured.
  const auto step = [&](int phase) {
    ++k;
    const ImuIntegrals m = truth.imu((k - 1) * kPeriod_s);
    const auto t_us = static_cast<std::uint64_t>(k) * 10'000u;
    const ImuDelta d{t_us, kPeriod_s, to_vec3(m.dangle), to_vec3(m.dvel)};
    const Kinematics kin = kinematics(k * kPeriod_s);
    const int late = horizon ? cfg.horizon_periods : 0;
    const Kinematics kin_gnss = kinematics((k - late) * kPeriod_s);
    const GnssSample g{t_us - static_cast<std::uint64_t>(late) * 10'000u, to_vec3(truth.gnss_pos(kin_gnss)),
                       to_vec3(truth.gnss_vel(kin_gnss))};
    const MagSample mag{t_us, to_vec3(truth.mag(kin))};
    const BaroSample baro{t_us, truth.baro(kin)};
    const MocapSample mocap{t_us, to_vec3(truth.mocap_pos(kin)), to_quat(truth.mocap_att(kin))};
    const bool measured = phase == 2;
    if (measured && (measure_predict || output_only)) CALLGRIND_START_INSTRUMENTATION;
    (void)ekf.predict_output(d);
    if (measured && output_only) CALLGRIND_STOP_INSTRUMENTATION;
    ekf.update();
    if (measured && !measure_predict && !output_only) CALLGRIND_START_INSTRUMENTATION;
    const bool gnss_profile = phase == 0 || (measured && is(stage, "period-gnss"));
    if (gnss_profile || (measured && is(stage, "mag"))) (void)ekf.fuse_mag(mag);
    if ((gnss_profile && k % 2 == 0) || (measured && is(stage, "baro"))) (void)ekf.fuse_baro(baro);
    if ((gnss_profile && k % 20 == 0) || (measured && is(stage, "gnss"))) (void)ekf.fuse_gnss(g);
    if (measured && (is(stage, "mocap") || is(stage, "period-mocap"))) (void)ekf.fuse_mocap(mocap);
    if (measured && !output_only) CALLGRIND_STOP_INSTRUMENTATION;
  };
  for (int i = 0; i < 2000; ++i) step(0);
  for (int i = 0; i < 2 * kMaxHorizonPeriods; ++i) step(1);
  for (int i = 0; i < kCalls; ++i) step(2);
  std::printf("%s: %d calls; GNSS %u fused, %u gated; mocap %u fused; flags 0x%x\n", stage, kCalls,
              ekf.counters().sensor[0].fused, ekf.counters().sensor[0].rejected_gate,
              ekf.counters().sensor[1].fused, ekf.health().flags);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: windhover_nav_cost predict-output|predict|predict-h0|period-gnss|period-mocap|gnss|mocap|baro|mag\n");
    return 2;
  }
  const char* stages[] = {"predict-output", "predict", "predict-h0", "period-gnss", "period-mocap", "gnss", "mocap", "baro", "mag"};
  for (const char* s : stages)
    if (std::strcmp(argv[1], s) == 0) return run(s);
  std::fprintf(stderr, "windhover_nav_cost: unknown stage '%s'\n", argv[1]);
  return 2;
}
