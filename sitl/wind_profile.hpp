// The wind model of section 4.3.1: log profile (40), drag (41)-(43), a step at t = 4 s with
// Gaussian noise at 10 dB SNR, or the sine profile (44).
//
// Choices the paper leaves open (docs/model.md, "Wind"):
//  - the noise is on the wind speed v_w(Z=20), one draw per control period (begin_period),
//    so the disturbance is smooth inside a period; sigma = mean / sqrt(10^(SNR/10));
//  - the sine profile (44) starts at the same onset as the step, and carries the same noise
//    (sigma from its mean, 12 m/s);
//  - below Z = C the log profile (40) would reverse the wind: v_w is 0 there;
//  - the noise generator is the project's own (splitmix64 + Box-Muller), so a seed gives the
//    same wind on every platform and standard library.
//
// Beyond the paper, for scenario files: 1-cosine gusts and a breakpoint table of the wind
// speed at 20 m, flowing through the same log profile and drag. Their noise is off unless
// set (noise_sigma_mps, or snr_db against v20_mps).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "sitl/profiles.hpp"
#include "sitl/wind.hpp"

namespace windhover::sitl {

inline constexpr std::size_t kMaxGusts = 8;
inline constexpr std::size_t kMaxWindBreakpoints = 32;

/// A 1-cosine gust on v_w(Z = 20 m): amplitude (1 - cos(2 pi (t - start) / duration)) / 2.
struct Gust {
  double start_s = 0.0;
  double duration_s = 1.0;
  double amplitude_mps = 0.0;  ///< peak added speed
};

struct WindBreakpoint {
  double t_s = 0.0;
  double v20_mps = 0.0;
};

struct WindParams {
  WindProfile profile = WindProfile::kStep;
  double onset_s = 4.0;          ///< step (and sine) onset
  double v20_mps = 12.0;         ///< mean v_w(Z = 20 m); X and Y see twice it, (41)-(42)
  double sine_amplitude_mps = 6.0;  ///< (44): 12 + 6 sin(2 pi t / 4)
  double sine_period_s = 4.0;
  double snr_db = 10.0;          ///< mean-to-noise power ratio of the wind speed
  bool noise = true;             ///< false: the mean profile only
  double noise_sigma_mps = NAN;  ///< overrides snr_db when finite
  double steady_mps = 0.0;       ///< gusts: the speed the gusts add to (from t = 0)
  std::uint8_t gust_count = 0;
  std::array<Gust, kMaxGusts> gusts{};
  std::uint8_t breakpoint_count = 0;  ///< breakpoints: v_w(20 m), linear between, held outside
  std::array<WindBreakpoint, kMaxWindBreakpoints> breakpoints{};
  double log_c = 1.5;            ///< C of (40)
  double rho_air_kgpm3 = 1.2;    ///< Table 1
  std::array<double, 3> area_m2{0.0186, 0.0186, 0.0186};  ///< A_x, A_y, A_z (Table 1: A)
  double cd = 1.0;               ///< Table 1
  std::uint64_t seed = 1;

  constexpr WindParams() noexcept = default;
  // NOLINTNEXTLINE(google-explicit-constructor): a profile with the paper's numbers
  constexpr WindParams(WindProfile p) noexcept : profile(p) {}
};

inline std::string_view name(const WindParams& w) noexcept { return name(w.profile); }

/// Deterministic Gaussian source: splitmix64 and the Box-Muller transform.
class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed) noexcept : state_(seed) {}
  double next() noexcept;  ///< N(0, 1)

 private:
  std::uint64_t next_u64() noexcept;
  std::uint64_t state_;
  double spare_ = 0.0;
  bool have_spare_ = false;
};

class PaperWind final : public WindModel {
 public:
  explicit PaperWind(const WindParams& params) noexcept;

  void begin_period(double t_s) noexcept override;
  std::array<double, 3> disturbance_mps2(double t_s, const State& x,
                                         double mass_kg) const noexcept override;

  /// v_w(Z = 20 m) of the current period, noise included [m/s].
  [[nodiscard]] double v20_now_mps() const noexcept { return v20_now_; }
  /// v_w(Z) of (40) for the current period.
  [[nodiscard]] double speed_at_mps(double z_m) const noexcept;
  [[nodiscard]] const WindParams& params() const noexcept { return p_; }

 private:
  [[nodiscard]] double mean_v20_mps(double t_s) const noexcept;

  WindParams p_;
  GaussianNoise noise_;
  double sigma_mps_;
  double v20_now_ = 0.0;
};

}  // namespace windhover::sitl
