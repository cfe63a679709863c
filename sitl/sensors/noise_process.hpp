// The stochastic processes of the sensor models, each drawing from its own seeded stream of the
// project's generator (splitmix64 + Box-Muller, sitl/wind_profile.hpp), so a seed gives the same
// samples on every platform:
//  - white noise of a density N [unit/sqrt(Hz)] sampled every dt: sigma = N / sqrt(dt);
//  - a random walk of density q [unit/sqrt(s)]: b += q sqrt(dt) n, so sigma(b(t)) = q sqrt(t);
//  - a first-order Gauss-Markov process of stationary sigma s and correlation time tau:
//    b_{k+1} = a b_k + s sqrt(1 - a^2) n, a = exp(-dt / tau), started from its stationary law,
//    so E[b(t) b(t + T)] = s^2 exp(-T / tau).
#pragma once

#include <cstdint>

#include "sitl/wind_profile.hpp"

namespace windhover::sitl {

/// A seed for one sensor's stream: the suite's seed mixed with the stream's number, so that
/// enabling one sensor does not change the samples of another.
std::uint64_t sensor_stream_seed(std::uint64_t seed, std::uint64_t stream) noexcept;

/// Per-sample sigma of white noise of density N sampled every dt.
double white_sigma(double density_per_rthz, double dt_s) noexcept;

class RandomWalk {
 public:
  RandomWalk(double density_per_rts, double dt_s, double initial) noexcept;
  double step(GaussianNoise& rng) noexcept;  ///< advances by dt, returns the new value
  [[nodiscard]] double value() const noexcept { return b_; }

 private:
  double step_sigma_;
  double b_;
};

class GaussMarkov {
 public:
  /// b_0 = sigma * n0 (the stationary law); n0 is the caller's first draw of rng.
  GaussMarkov(double sigma, double tau_s, double dt_s, GaussianNoise& rng) noexcept;
  double step(GaussianNoise& rng) noexcept;
  [[nodiscard]] double value() const noexcept { return b_; }

 private:
  double a_;
  double drive_sigma_;
  double b_;
};

}  // namespace windhover::sitl
