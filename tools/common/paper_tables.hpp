// The paper's published values (Tables 3 and 4, payload step), for comparison only: nothing
// in the firmware or the plant reads them.
#pragma once

#include <array>

#include "firmware/trajectory/trajectory.hpp"

namespace windhover::paper {

/// One row: MSE x, y, z, T then MAX x, y, z, T.
struct Row {
  trajectory::Kind kind;
  std::array<double, 4> mse;
  std::array<double, 4> max;
};

/// Table 3 / Table 4, "PID" columns (mass tripled at t = 4 s, no estimator).
inline constexpr std::array<Row, 6> kPidPayloadStep = {{
    {trajectory::Kind::kLinear, {0.0707, 0.0708, 21.9021, 3.8267}, {1.0270, 1.0270, 9.7835, 9.7835}},
    {trajectory::Kind::kCircular, {0.2775, 0.0729, 21.9026, 3.8657}, {2.0, 1.0562, 9.7836, 9.7837}},
    {trajectory::Kind::kHelical, {0.1053, 0.0148, 18.2737, 3.2131}, {1.0, 0.2074, 9.2655, 9.2675}},
    {trajectory::Kind::kCyclicHelical, {0.2145, 0.1212, 17.5445, 3.1897}, {1.0, 0.6163, 9.1763, 9.1937}},
    {trajectory::Kind::kLemniscate, {0.0916, 0.0020, 18.2297, 3.1981}, {1.0, 0.0962, 9.2541, 9.2544}},
    {trajectory::Kind::kHelicalLemniscate, {0.1060, 0.0166, 18.2335, 3.2087}, {1.0, 0.2703, 9.2549, 9.2553}},
}};

/// The tolerance issue 2 sets: +-10 %, or +-0.002 absolute where the paper's value is < 0.02.
inline bool within_paper_tolerance(double ours, double paper) {
  const double tol = paper < 0.02 ? 0.002 : 0.10 * paper;
  return ours >= paper - tol && ours <= paper + tol;
}

}  // namespace windhover::paper
