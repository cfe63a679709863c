// Eigen's own runtime guard: in the asan tree every object, the estimators' library among them
// (firmware/nn is headers, compiled into it), is built with EIGEN_RUNTIME_NO_MALLOC and
// assertions on (tests/alloc/CMakeLists.txt; check_guard_flags.py checks the library's compile
// commands), so any heap allocation inside Eigen while the guard is down aborts. 10 000 ticks
// through offline and online training with the guard down.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

#include "firmware/estimation/estimator_bank.hpp"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "this test needs EIGEN_RUNTIME_NO_MALLOC"
#endif
#ifdef NDEBUG
#error "this test needs Eigen's assertions (NDEBUG undefined)"
#endif

namespace {

using namespace windhover::estimation;

TEST(EigenNoMallocDeathTest, GuardAbortsOnADynamicAllocation) {
  // The guard is live: a dynamic-size matrix with malloc forbidden aborts the process.
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        Eigen::MatrixXd m(50, 50);
        m.setZero();
        Eigen::internal::set_is_malloc_allowed(true);
      },
      "malloc");
}

PeriodData period(double t, double m, double dx, double dy) {
  PeriodData p;
  p.roll_start_rad = 0.05 * std::sin(1.3 * t);
  p.roll_end_rad = 0.05 * std::sin(1.3 * (t + 0.01));
  p.pitch_start_rad = 0.05 * std::cos(0.9 * t);
  p.pitch_end_rad = 0.05 * std::cos(0.9 * (t + 0.01));
  p.u1_rad2ps2 = (m * 9.81 + 0.5 * std::sin(4 * t)) / 3.13e-5;
  p.mass_est_kg = 0.52;
  const double f = 3.13e-5 * p.u1_rad2ps2 / m;
  p.acc_mps2[0] = -dx - std::sin(p.pitch_start_rad) * std::cos(p.roll_start_rad) * f;
  p.acc_mps2[1] = -dy + std::sin(p.roll_start_rad) * f;
  p.acc_mps2[2] = -9.81 + std::cos(p.pitch_start_rad) * std::cos(p.roll_start_rad) * f;
  return p;
}

TEST(EigenNoMalloc, EstimatorBankTrainsForTenThousandTicksWithoutEigenAllocating) {
  auto bank = std::make_unique<EstimatorBank>();  // init: may allocate
  BankEstimates e;
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 0; k < 10'000; ++k) {
    const double t = 0.01 * k;
    PeriodData p = period(t, t < 4.0 ? 0.52 : 1.56, t < 4.0 ? 0.0 : 8.0 + std::sin(t),
                          t < 4.0 ? 0.0 : -5.0);
    p.mass_est_kg = e.mass_kg > 0.0 ? e.mass_kg : 0.52;
    e = bank->step(p);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  const BankCounters c = bank->snapshot_counters();
  EXPECT_EQ(c.mass.offline_trainings, 1u);
  EXPECT_EQ(c.dist_x.offline_trainings, 1u);
  EXPECT_GT(c.dist_y.online_steps, 9'000u);
  EXPECT_TRUE(std::isfinite(e.mass_kg));
}

}  // namespace
