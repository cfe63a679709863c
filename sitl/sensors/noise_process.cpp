#include "sitl/sensors/noise_process.hpp"

#include <cmath>

namespace windhover::sitl {

std::uint64_t sensor_stream_seed(std::uint64_t seed, std::uint64_t stream) noexcept {
  // One splitmix64 finaliser over the pair: nearby seeds and streams give unrelated states.
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double white_sigma(double density, double dt_s) noexcept { return density / std::sqrt(dt_s); }

RandomWalk::RandomWalk(double density, double dt_s, double initial) noexcept
    : step_sigma_(density * std::sqrt(dt_s)), b_(initial) {}

double RandomWalk::step(GaussianNoise& rng) noexcept {
  b_ += step_sigma_ * rng.next();
  return b_;
}

GaussMarkov::GaussMarkov(double sigma, double tau_s, double dt_s, GaussianNoise& rng) noexcept
    : a_(tau_s > 0.0 ? std::exp(-dt_s / tau_s) : 0.0),
      drive_sigma_(sigma * std::sqrt(1.0 - a_ * a_)),
      b_(sigma * rng.next()) {}

double GaussMarkov::step(GaussianNoise& rng) noexcept {
  b_ = a_ * b_ + drive_sigma_ * rng.next();
  return b_;
}

}  // namespace windhover::sitl
