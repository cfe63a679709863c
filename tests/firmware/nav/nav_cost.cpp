// Instruction counts of the EKF's stages on the host, under callgrind:
//   tests/firmware/nav/nav_cost.sh build      (runs this program once per stage)
// With one argument, the stage, it warms a filter up on the truth of truth.hpp (gnss profile,
// 20 s) and then runs that stage kCalls times with callgrind's instrumentation on around the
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

int run(const char* stage) {
  const bool immediate = std::strcmp(stage, "predict") != 0 && std::strcmp(stage, "predict-h0") != 0 &&
                         std::strcmp(stage, "predict-gnss-due") != 0;
  EkfConfig cfg = config_for(TruthNoise{}, true);
  if (immediate || std::strcmp(stage, "predict-h0") == 0) cfg.delay_compensation = false;  // fuse now, horizon 0
  Ekf ekf;
  EkfInit init;
  const Kinematics k0 = kinematics(0);
  init.att = to_quat(k0.att);
  init.vel_mps = to_vec3(k0.vel);
  init.pos_m = to_vec3(k0.pos);
  if (!ekf.init(cfg, init)) return 1;
  Truth truth(11, TruthNoise{});
  int k = 0;
  const auto step = [&](bool measure_predict) {
    ++k;
    const ImuIntegrals m = truth.imu((k - 1) * kPeriod_s);
    const auto t_us = static_cast<std::uint64_t>(k) * 10'000u;
    const ImuDelta d{t_us, kPeriod_s, to_vec3(m.dangle), to_vec3(m.dvel)};
    const Kinematics kin = kinematics(k * kPeriod_s);
    const GnssSample g{t_us - static_cast<std::uint64_t>(cfg.horizon_periods) * 10'000u,
                       to_vec3(truth.gnss_pos(kinematics(k * kPeriod_s - cfg.horizon_periods * kPeriod_s))),
                       to_vec3(truth.gnss_vel(kin))};
    if (measure_predict && std::strcmp(stage, "predict-gnss-due") == 0) {
      // The GNSS sample waits in its buffer and is fused inside predict().
      (void)ekf.fuse_gnss(GnssSample{g.time_us + 10'000u, g.pos_m, g.vel_mps});
    }
    if (measure_predict) CALLGRIND_START_INSTRUMENTATION;
    (void)ekf.predict(d);
    if (measure_predict) CALLGRIND_STOP_INSTRUMENTATION;
    const MagSample mag{t_us, to_vec3(truth.mag(kin))};
    const BaroSample baro{t_us, truth.baro(kin)};
    const MocapSample mocap{t_us, to_vec3(truth.mocap_pos(kin)), to_quat(truth.mocap_att(kin))};
    const bool measure = !measure_predict && k > 2000;
    if (measure) CALLGRIND_START_INSTRUMENTATION;
    if (std::strcmp(stage, "mag") == 0 || !measure) (void)ekf.fuse_mag(mag);
    if (std::strcmp(stage, "baro") == 0 || (!measure && k % 2 == 0)) (void)ekf.fuse_baro(baro);
    if (std::strcmp(stage, "gnss") == 0 || (!measure && k % 20 == 0)) (void)ekf.fuse_gnss(g);
    if (std::strcmp(stage, "mocap") == 0) (void)ekf.fuse_mocap(mocap);
    if (measure) CALLGRIND_STOP_INSTRUMENTATION;
  };
  for (int i = 0; i < 2000; ++i) step(false);
  const bool predict_stage = !immediate;
  for (int i = 0; i < kCalls; ++i) step(predict_stage);
  std::printf("%s: %d calls, %u fused / %u gated GNSS, flags 0x%x\n", stage, kCalls,
              ekf.counters().sensor[0].fused, ekf.counters().sensor[0].rejected_gate, ekf.health().flags);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: windhover_nav_cost predict|predict-h0|predict-gnss-due|gnss|mocap|baro|mag\n");
    return 2;
  }
  const char* stages[] = {"predict", "predict-h0", "predict-gnss-due", "gnss", "mocap", "baro", "mag"};
  for (const char* s : stages)
    if (std::strcmp(argv[1], s) == 0) return run(s);
  std::fprintf(stderr, "windhover_nav_cost: unknown stage '%s'\n", argv[1]);
  return 2;
}
