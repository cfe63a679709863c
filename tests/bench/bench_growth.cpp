// Micro-benchmarks of the estimators' kernels and how their cost grows (Google Benchmark): the
// MLP forward pass, one Jacobian row, one online LM iteration in the N x N form (the window
// trainer, N samples < P), one offline LM epoch in the P x P form (the batch trainer: accumulate
// J'J, solve, trial error over the data set), against hidden size (10, 20, 40), online window
// (4, 8, 16) and offline data-set size (100, 200, 400). A benchmark, not a test: run it by hand,
// quote medians (tools/scripts/wcet/growth.sh runs it and writes the table and plot of docs/timing.md).
//   build/bin/windhover_growth_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// 40 hidden units make the P x P matrices (P = 241) larger than Eigen's fixed-size limit for
// objects that could sit on the stack; here they are on the heap (make_unique).
#define EIGEN_STACK_ALLOCATION_LIMIT 0
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "firmware/nn/batch_trainer.hpp"
#include "firmware/nn/mlp.hpp"
#include "firmware/nn/window_trainer.hpp"

namespace {

using windhover::nn::BatchTrainer;
using windhover::nn::LmConfig;
using windhover::nn::Mlp;
using windhover::nn::Sample;
using windhover::nn::WindowTrainer;

constexpr int kIn = 4;

template <int H>
using Net = Mlp<double, kIn, H>;

std::vector<Sample<double, kIn>> dataset(int n) {
  std::vector<Sample<double, kIn>> d(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    auto& s = d[static_cast<std::size_t>(i)];
    s.x << std::sin(0.1 * i), std::cos(0.07 * i), 0.3 * std::sin(0.05 * i), 0.1 * std::cos(0.3 * i);
    s.target = 0.2 * std::sin(0.1 * i) + 0.1 * std::cos(0.23 * i) - 0.5;
  }
  return d;
}

template <int H>
void BM_Forward(benchmark::State& state) {
  Net<H> net;
  net.initialize(1);
  const auto d = dataset(64);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(net.forward(d[i].x));
    i = (i + 1) & 63u;
  }
}

template <int H>
void BM_JacobianRow(benchmark::State& state) {
  Net<H> net;
  net.initialize(1);
  const auto d = dataset(64);
  typename Net<H>::Params row;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(net.forward_with_gradient(d[i].x, row));
    benchmark::ClobberMemory();
    i = (i + 1) & 63u;
  }
}

/// One online LM iteration (N x N form). Arg 1: as flown from these weights (the first trial
/// is taken). Arg 4: all four mu trials run (the stuck-sensor worst case): a negative mu
/// makes every trial a tiny ascent step, which the error test rejects; the cost of a trial
/// does not depend on mu. The weights are restored each time: every iteration is the same.
template <int H, int N>
void BM_OnlineIteration(benchmark::State& state) {
  Net<H> net;
  net.initialize(1);
  const auto d = dataset(N);
  auto trainer = std::make_unique<WindowTrainer<Net<H>, N>>();
  LmConfig cfg;
  cfg.max_trials = static_cast<int>(state.range(0));
  if (cfg.max_trials > 1) cfg.mu_init = -1e12;
  const typename Net<H>::Params w = net.params();
  int trials = 0;
  for (auto _ : state) {
    net.params() = w;
    const auto r = trainer->iterate(net, d.data(), N, cfg);
    trials += r.trials;
    benchmark::DoNotOptimize(r.sse_after);
  }
  state.counters["trials"] = benchmark::Counter(trials, benchmark::Counter::kAvgIterations);
}

/// One offline LM epoch (P x P form): accumulate J'J and J'e over the data set, one solve, the
/// trial error (the batch trainer's units until its first accepted or rejected step).
template <int H, int D>
void BM_OfflineEpoch(benchmark::State& state) {
  Net<H> net;
  net.initialize(1);
  const auto d = dataset(D);
  auto batch = std::make_unique<BatchTrainer<Net<H>, 50>>();
  LmConfig cfg;
  cfg.max_epochs = 1;
  const typename Net<H>::Params w = net.params();
  for (auto _ : state) {
    net.params() = w;
    batch->start(net, d.data(), D, cfg);
    while (!batch->done() && batch->stats().solves < 1) batch->work(1);
    while (!batch->done() && batch->phase() == BatchTrainer<Net<H>, 50>::Phase::kTrial) batch->work(1);
    benchmark::DoNotOptimize(net.params());
  }
}

}  // namespace

BENCHMARK(BM_Forward<10>);
BENCHMARK(BM_Forward<20>);
BENCHMARK(BM_Forward<40>);
BENCHMARK(BM_JacobianRow<10>);
BENCHMARK(BM_JacobianRow<20>);
BENCHMARK(BM_JacobianRow<40>);
// Hidden size at the wind networks' window (8), one trial and all four.
BENCHMARK(BM_OnlineIteration<10, 8>)->Arg(1)->Arg(4);
BENCHMARK(BM_OnlineIteration<20, 8>)->Arg(1)->Arg(4);
BENCHMARK(BM_OnlineIteration<40, 8>)->Arg(1)->Arg(4);
// Window length at 20 hidden units (4: the mass network's, 8: the wind networks').
BENCHMARK(BM_OnlineIteration<20, 4>)->Arg(1)->Arg(4);
BENCHMARK(BM_OnlineIteration<20, 16>)->Arg(1)->Arg(4);
// Offline epoch: hidden size at 200 samples, data-set size at 20 hidden units.
BENCHMARK(BM_OfflineEpoch<10, 200>);
BENCHMARK(BM_OfflineEpoch<20, 200>);
BENCHMARK(BM_OfflineEpoch<40, 200>);
BENCHMARK(BM_OfflineEpoch<20, 100>);
BENCHMARK(BM_OfflineEpoch<20, 400>);

BENCHMARK_MAIN();
