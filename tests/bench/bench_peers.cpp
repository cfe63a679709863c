// windhover's Levenberg-Marquardt against cminpack's lmder and Eigen's unsupported
// LevenbergMarquardt, side by side in one run on the same data, network and starting weights:
//   online: the X network's window of 8 samples (starting weights: the network after its
//           offline training), one windhover iteration (as one control tick does) against the
//           peers' iterations and their time to the loss that iteration reaches;
//   offline: the 2 s data set (200 samples) from the Nguyen-Widrow start, windhover's batch
//           trainer run to its end (15 epochs) against the peers to the same final loss.
// MINPACK's solvers need at least as many residuals as parameters (m >= n), so the online
// window is padded with zero residual rows (same minimum, same steps) for them; windhover
// solves the 8 x 8 form instead. Times are medians of repeated runs on this machine.
//   build/bin/windhover_peer_bench [--json] [--reps N]
#include <cminpack.h>

#include <unsupported/Eigen/LevenbergMarquardt>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "firmware/estimation/estimator_bank.hpp"
#include "firmware/nn/batch_trainer.hpp"
#include "firmware/nn/window_trainer.hpp"
#include "tests/bench/peer_problem.hpp"

namespace {

using Net = windhover::estimation::EstimatorNet;
using SampleT = windhover::nn::Sample<double, Net::kInputs>;
constexpr int P = Net::kParams;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// Residuals and Jacobian of the network on a sample set, padded to m rows.
struct Problem {
  const std::vector<SampleT>* samples;
  int m;  ///< rows the peers see (>= samples, >= P)
  mutable Net net;
  void residuals(const double* w, double* r) const {
    net.params() = Eigen::Map<const Net::Params>(w);
    const int n = static_cast<int>(samples->size());
    for (int i = 0; i < n; ++i) r[i] = net.forward((*samples)[static_cast<std::size_t>(i)].x) - (*samples)[static_cast<std::size_t>(i)].target;
    for (int i = n; i < m; ++i) r[i] = 0.0;
  }
  /// Column-major m x P.
  void jacobian(const double* w, double* J, int ld) const {
    net.params() = Eigen::Map<const Net::Params>(w);
    Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>> Jm(J, m, P, Eigen::OuterStride<>(ld));
    Jm.setZero();
    const int n = static_cast<int>(samples->size());
    Eigen::Matrix<double, P, 1> g;
    for (int i = 0; i < n; ++i) {
      net.forward_with_gradient((*samples)[static_cast<std::size_t>(i)].x, g);
      Jm.row(i) = g.transpose();
    }
  }
  double sse(const double* w) const {
    std::vector<double> r(static_cast<std::size_t>(m));
    residuals(w, r.data());
    double s = 0;
    for (double x : r) s += x * x;
    return s;
  }
};

struct PeerRun {
  double seconds = 0;
  int iterations = 0;  ///< Jacobian evaluations
  double sse = 0;
  bool reached = false;
};

// ---- cminpack lmder ----------------------------------------------------------------------------
struct MinpackCtx {
  const Problem* pb;
  double stop_sse;  ///< < 0: run to the solver's own convergence
  bool reached = false;
  double best = 1e300;
};

int minpack_fcn(void* p, int m, int n, const double* x, double* fvec, double* fjac, int ldfjac, int iflag) {
  auto* c = static_cast<MinpackCtx*>(p);
  (void)m;
  (void)n;
  if (iflag == 1) {
    c->pb->residuals(x, fvec);
    double s = 0;
    for (int i = 0; i < c->pb->m; ++i) s += fvec[i] * fvec[i];
    c->best = std::min(c->best, s);
    if (c->stop_sse >= 0 && s <= c->stop_sse) {
      c->reached = true;
      return -1;
    }
  } else if (iflag == 2) {
    c->pb->jacobian(x, fjac, ldfjac);
  }
  return 0;
}

PeerRun run_minpack(const Problem& pb, const Net::Params& w0, double stop_sse, int maxfev) {
  const int m = pb.m;
  std::vector<double> x(w0.data(), w0.data() + P), fvec(static_cast<std::size_t>(m)),
      fjac(static_cast<std::size_t>(m) * P), diag(P), qtf(P), wa1(P), wa2(P), wa3(P), wa4(static_cast<std::size_t>(m));
  std::vector<int> ipvt(P);
  int nfev = 0, njev = 0;
  MinpackCtx ctx{&pb, stop_sse};
  const auto t0 = Clock::now();
  (void)lmder(minpack_fcn, &ctx, m, P, x.data(), fvec.data(), fjac.data(), m, 1e-15, 1e-15, 0.0, maxfev,
              diag.data(), 1, 100.0, 0, &nfev, &njev, ipvt.data(), qtf.data(), wa1.data(), wa2.data(),
              wa3.data(), wa4.data());
  PeerRun r;
  r.seconds = seconds_since(t0);
  r.iterations = njev;
  r.sse = ctx.best;
  r.reached = stop_sse < 0 || ctx.reached;
  return r;
}

// ---- Eigen unsupported LevenbergMarquardt -------------------------------------------------------
struct EigenFunctor : Eigen::DenseFunctor<double> {
  const Problem* pb;
  explicit EigenFunctor(const Problem& p) : Eigen::DenseFunctor<double>(P, p.m), pb(&p) {}
  int operator()(const InputType& x, ValueType& fvec) const {
    pb->residuals(x.data(), fvec.data());
    return 0;
  }
  int df(const InputType& x, JacobianType& fjac) const {
    pb->jacobian(x.data(), fjac.data(), static_cast<int>(fjac.outerStride()));
    return 0;
  }
};

PeerRun run_eigen(const Problem& pb, const Net::Params& w0, double stop_sse, int max_iter) {
  EigenFunctor f(pb);
  Eigen::LevenbergMarquardt<EigenFunctor> lm(f);
  lm.setFtol(1e-15);
  lm.setXtol(1e-15);
  lm.setGtol(0.0);
  lm.setMaxfev(10 * max_iter);
  Eigen::VectorXd x = w0;
  PeerRun r;
  const auto t0 = Clock::now();
  auto status = lm.minimizeInit(x);
  double best = lm.fvec().squaredNorm();
  while ((status == Eigen::LevenbergMarquardtSpace::NotStarted ||
          status == Eigen::LevenbergMarquardtSpace::Running) &&
         lm.njev() < max_iter) {
    status = lm.minimizeOneStep(x);
    best = std::min(best, lm.fvec().squaredNorm());
    if (stop_sse >= 0 && best <= stop_sse) {
      r.reached = true;
      break;
    }
  }
  r.seconds = seconds_since(t0);
  r.iterations = static_cast<int>(lm.njev());
  r.sse = best;
  r.reached = r.reached || stop_sse < 0;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  bool json = false;
  int reps = 21;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--json") == 0) json = true;
    else if (std::strcmp(argv[i], "--reps") == 0 && i + 1 < argc) reps = std::max(1, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: windhover_peer_bench [--json] [--reps N]\n");
      return 2;
    }
  }
  // Data: 200 offline samples, and an online window of 8 later samples.
  const std::vector<SampleT> all = windhover::bench::x_samples(1000);
  const std::vector<SampleT> offline(all.begin(), all.begin() + 200);
  const std::vector<SampleT> window(all.begin() + 600, all.begin() + 608);
  const windhover::nn::LmConfig cfg{};

  Net init;
  init.initialize(3);
  // Windhover's offline training (the firmware's batch trainer, run to its end).
  auto batch = std::make_unique<windhover::nn::BatchTrainer<Net, windhover::estimation::kBatchRowsPerUnit>>();
  std::vector<double> t_off;
  Net trained;
  int off_jacobians = 0;
  for (int r = 0; r < std::max(3, reps / 4); ++r) {
    Net net = init;
    int passes = 0;
    const auto t0 = Clock::now();
    batch->start(net, offline.data(), static_cast<int>(offline.size()), cfg);
    using Phase = windhover::nn::BatchTrainer<Net, windhover::estimation::kBatchRowsPerUnit>::Phase;
    while (!batch->done()) {
      const bool was_acc = batch->phase() == Phase::kAccumulate;
      batch->work(1);
      if (was_acc && batch->phase() != Phase::kAccumulate) ++passes;
    }
    t_off.push_back(seconds_since(t0));
    trained = net;
    off_jacobians = passes;
  }
  const double off_sse_w = windhover::nn::sum_squared_error(trained, offline.data(), 200);

  // Windhover's online iteration (the firmware's window trainer, 8 x 8 form).
  auto wt = std::make_unique<windhover::nn::WindowTrainer<Net, 8>>();
  std::vector<double> t_on;
  double on_sse_w = 0;
  for (int r = 0; r < reps * 20; ++r) {
    Net net = trained;
    const auto t0 = Clock::now();
    const auto res = wt->iterate(net, window.data(), 8, cfg);
    t_on.push_back(seconds_since(t0));
    on_sse_w = res.sse_after;
  }
  const double on_sse_start = windhover::nn::sum_squared_error(trained, window.data(), 8);

  Problem pb_on{&window, P, Net{}};
  Problem pb_off{&offline, 200, Net{}};
  auto med = [reps](const std::function<PeerRun()>& f, PeerRun& last) {
    std::vector<double> t;
    for (int r = 0; r < reps; ++r) {
      last = f();
      t.push_back(last.seconds);
    }
    return median(t);
  };
  PeerRun mp_on_it, ei_on_it, mp_on_eq, ei_on_eq, mp_off_it, ei_off_it, mp_off_eq, ei_off_eq;
  const double t_mp_on_it = med([&] { return run_minpack(pb_on, trained.params(), -1, 60); }, mp_on_it);
  const double t_ei_on_it = med([&] { return run_eigen(pb_on, trained.params(), -1, 20); }, ei_on_it);
  const double t_mp_on_eq = med([&] { return run_minpack(pb_on, trained.params(), on_sse_w, 2000); }, mp_on_eq);
  const double t_ei_on_eq = med([&] { return run_eigen(pb_on, trained.params(), on_sse_w, 500); }, ei_on_eq);
  const int off_reps = std::max(3, reps / 4);
  auto med_off = [off_reps](const std::function<PeerRun()>& f, PeerRun& last) {
    std::vector<double> t;
    for (int r = 0; r < off_reps; ++r) {
      last = f();
      t.push_back(last.seconds);
    }
    return median(t);
  };
  const double t_mp_off_it = med_off([&] { return run_minpack(pb_off, init.params(), -1, 60); }, mp_off_it);
  const double t_ei_off_it = med_off([&] { return run_eigen(pb_off, init.params(), -1, 20); }, ei_off_it);
  const double t_mp_off_eq = med_off([&] { return run_minpack(pb_off, init.params(), off_sse_w, 5000); }, mp_off_eq);
  const double t_ei_off_eq = med_off([&] { return run_eigen(pb_off, init.params(), off_sse_w, 1000); }, ei_off_eq);

  const double w_on_it = median(t_on);
  const double w_off = median(t_off);
  const double w_off_it = w_off / off_jacobians;
  auto per = [](double t, const PeerRun& r) { return r.iterations > 0 ? t / r.iterations : 0.0; };
  nlohmann::json j;
  auto row = [&](const char* name, double w, double mp, double ei, const PeerRun* mpr, const PeerRun* eir) {
    nlohmann::json x;
    x["windhover_us"] = w * 1e6;
    x["cminpack_us"] = mp * 1e6;
    x["eigen_us"] = ei * 1e6;
    x["cminpack_over_windhover"] = mp / w;
    x["eigen_over_windhover"] = ei / w;
    if (mpr != nullptr) {
      x["cminpack_reached"] = mpr->reached;
      x["cminpack_iterations"] = mpr->iterations;
      x["eigen_reached"] = eir->reached;
      x["eigen_iterations"] = eir->iterations;
    }
    j[name] = x;
  };
  row("online_per_iteration", w_on_it, per(t_mp_on_it, mp_on_it), per(t_ei_on_it, ei_on_it), nullptr, nullptr);
  row("online_to_equal_loss", w_on_it, t_mp_on_eq, t_ei_on_eq, &mp_on_eq, &ei_on_eq);
  row("offline_per_iteration", w_off_it, per(t_mp_off_it, mp_off_it), per(t_ei_off_it, ei_off_it), nullptr, nullptr);
  row("offline_to_equal_loss", w_off, t_mp_off_eq, t_ei_off_eq, &mp_off_eq, &ei_off_eq);
  j["online_sse"] = {{"start", on_sse_start}, {"windhover_one_iteration", on_sse_w},
                     {"cminpack", mp_on_eq.sse}, {"eigen", ei_on_eq.sse}};
  j["offline_sse"] = {{"start", windhover::nn::sum_squared_error(init, offline.data(), 200)},
                      {"windhover_final", off_sse_w}, {"windhover_jacobians", off_jacobians},
                      {"cminpack", mp_off_eq.sse}, {"eigen", ei_off_eq.sse}};
  if (json) {
    std::printf("%s\n", j.dump().c_str());
    return 0;
  }
  std::printf("LM peers, X network (P = %d), medians of %d runs (offline: %d)\n", P, reps, off_reps);
  std::printf("online window 8: start SSE %.3e, windhover one iteration -> %.3e\n", on_sse_start, on_sse_w);
  std::printf("offline 200 samples: start SSE %.3e, windhover batch (%d Jacobians) -> %.3e\n",
              windhover::nn::sum_squared_error(init, offline.data(), 200), off_jacobians, off_sse_w);
  std::printf("\n%-24s %14s %14s %14s %10s %10s\n", "", "windhover [us]", "cminpack [us]", "Eigen LM [us]",
              "cminpack/w", "Eigen/w");
  for (const char* k : {"online_per_iteration", "online_to_equal_loss", "offline_per_iteration", "offline_to_equal_loss"}) {
    const auto& x = j[k];
    std::printf("%-24s %14.2f %14.2f %14.2f %9.1fx %9.1fx", k, x["windhover_us"].get<double>(),
                x["cminpack_us"].get<double>(), x["eigen_us"].get<double>(),
                x["cminpack_over_windhover"].get<double>(), x["eigen_over_windhover"].get<double>());
    if (x.contains("cminpack_reached")) {
      std::printf("  (cminpack %s in %d it, Eigen %s in %d it)", x["cminpack_reached"].get<bool>() ? "reached" : "DID NOT reach",
                  x["cminpack_iterations"].get<int>(), x["eigen_reached"].get<bool>() ? "reached" : "DID NOT reach",
                  x["eigen_iterations"].get<int>());
    }
    std::printf("\n");
  }
  return 0;
}
