// Cost of the neural estimators' work per control tick (Google Benchmark): one online tick of
// the bank with all three networks learning, and each unit of the offline training (the
// bound a tick may spend on it). A benchmark, not a test: run it by hand, quote medians.
//   build/bin/windhover_estimator_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "firmware/estimation/estimator_bank.hpp"

namespace {

using namespace windhover::estimation;

PeriodData period(int k) {
  const double t = 0.01 * k;
  PeriodData p;
  p.roll_start_rad = 0.05 * std::sin(1.3 * t);
  p.roll_end_rad = 0.05 * std::sin(1.3 * (t + 0.01));
  p.pitch_start_rad = 0.05 * std::cos(0.9 * t);
  p.pitch_end_rad = 0.05 * std::cos(0.9 * (t + 0.01));
  const double m = t < 4.0 ? 0.52 : 1.56;
  p.u1_rad2ps2 = (m * 9.81 + 0.5 * std::sin(4 * t)) / 3.13e-5;
  p.mass_est_kg = m;
  const double f = 3.13e-5 * p.u1_rad2ps2 / m;
  p.acc_mps2[0] = -3.0 - std::sin(p.pitch_start_rad) * std::cos(p.roll_start_rad) * f;
  p.acc_mps2[1] = 2.0 + std::sin(p.roll_start_rad) * f;
  p.acc_mps2[2] = -9.81 + std::cos(p.pitch_start_rad) * std::cos(p.roll_start_rad) * f;
  return p;
}

void BM_OnlineTick(benchmark::State& state) {
  auto bank = std::make_unique<EstimatorBank>();
  int k = 0;
  for (; k < 600; ++k) (void)bank->step(period(k));  // all three networks online
  if (!(bank->mass().ready() && bank->dist_x().ready() && bank->dist_y().ready())) {
    state.SkipWithError("networks not online");
    return;
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(bank->step(period(k)));
    k = k < 1400 ? k + 1 : 600;
  }
}
BENCHMARK(BM_OnlineTick);

using Batch = windhover::nn::BatchTrainer<EstimatorNet, kBatchRowsPerUnit>;

struct BatchFixture {
  EstimatorNet net;
  std::vector<windhover::nn::Sample<double, 4>> data;
  std::unique_ptr<Batch> batch = std::make_unique<Batch>();
  BatchFixture() : data(kOfflineSamples) {
    net.initialize(1);
    for (int i = 0; i < kOfflineSamples; ++i) {
      auto& s = data[static_cast<std::size_t>(i)];
      s.x << std::sin(0.1 * i), std::cos(0.07 * i), 0.3 * std::sin(0.05 * i), 0.1;
      s.target = 0.2 * std::sin(0.1 * i) - 0.5;
    }
  }
};

void BM_BatchUnitAccumulate(benchmark::State& state) {
  BatchFixture f;
  for (auto _ : state) {
    state.PauseTiming();
    f.batch->start(f.net, f.data.data(), kOfflineSamples, windhover::nn::LmConfig{});
    state.ResumeTiming();
    f.batch->work(1);  // 50 Jacobian rows + rank-50 update of J'J
  }
}
BENCHMARK(BM_BatchUnitAccumulate)->Iterations(300);  // bounded: the untimed set-up dominates

void BM_BatchUnitSolve(benchmark::State& state) {
  BatchFixture f;
  for (auto _ : state) {
    state.PauseTiming();
    f.batch->start(f.net, f.data.data(), kOfflineSamples, windhover::nn::LmConfig{});
    f.batch->work(kOfflineSamples / kBatchRowsPerUnit);  // J'J complete
    state.ResumeTiming();
    f.batch->work(1);  // LDLT of the 121 x 121 system and the step
  }
}
BENCHMARK(BM_BatchUnitSolve)->Iterations(300);

void BM_BatchUnitTrial(benchmark::State& state) {
  BatchFixture f;
  for (auto _ : state) {
    state.PauseTiming();
    f.batch->start(f.net, f.data.data(), kOfflineSamples, windhover::nn::LmConfig{});
    f.batch->work(kOfflineSamples / kBatchRowsPerUnit + 1);  // accumulated and solved
    state.ResumeTiming();
    f.batch->work(1);  // trial error on 50 rows
  }
}
BENCHMARK(BM_BatchUnitTrial)->Iterations(300);

}  // namespace

BENCHMARK_MAIN();
