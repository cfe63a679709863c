// The estimator slot: where the controller gets m_est, distX_est, distY_est from.
//
// Modes: nominal (the model mass, no disturbance: the paper's "PID" columns) and oracle (the
// true values from the SITL harness: the floor the neural estimators are measured against).
// The neural estimators (issue 4) plug in here as a third mode.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace windhover::estimation {

enum class Mode : std::uint8_t { kNominal, kNeuro, kOracle };

std::string_view name(Mode mode) noexcept;
std::optional<Mode> mode_from_name(std::string_view name) noexcept;

struct Estimates {
  double mass_kg = 0.0;
  double dist_x_mps2 = 0.0;  ///< dist_w X of (37): the controller adds it to rX in (20)
  double dist_y_mps2 = 0.0;  ///< dist_w Y of (38)
};

/// The disturbance truth a SITL plant can publish (never present on a real aircraft).
struct Truth {
  double mass_kg = 0.0;
  double dist_x_mps2 = 0.0;
  double dist_y_mps2 = 0.0;
  double dist_z_mps2 = 0.0;
};

class EstimatorSlot {
 public:
  EstimatorSlot(Mode mode, double nominal_mass_kg) noexcept
      : mode_(mode), nominal_{nominal_mass_kg, 0.0, 0.0} {}

  /// Oracle input; ignored in nominal mode.
  void set_truth(const Truth& truth) noexcept {
    truth_ = truth;
    have_truth_ = true;
  }

  /// The estimates for this control sample. An oracle without truth (frames missing) falls
  /// back to nominal and counts it.
  Estimates current() noexcept {
    if (mode_ == Mode::kNominal) return nominal_;
    if (!have_truth_) {
      ++oracle_fallbacks_;
      return nominal_;
    }
    return {truth_.mass_kg, truth_.dist_x_mps2, truth_.dist_y_mps2};
  }

  [[nodiscard]] Mode mode() const noexcept { return mode_; }
  [[nodiscard]] std::uint32_t oracle_fallbacks() const noexcept { return oracle_fallbacks_; }

 private:
  Mode mode_;
  Estimates nominal_;
  Truth truth_{};
  bool have_truth_ = false;
  std::uint32_t oracle_fallbacks_ = 0;
};

}  // namespace windhover::estimation
