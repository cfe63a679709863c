// The paper's published values (Tables 3-6), for comparison only: nothing in the firmware or
// the plant reads them. Transcribed as printed, slips included (docs/model.md): Table 3's
// lemniscate neuro MSE_y, 0.003, is bold although the PID value beside it is smaller.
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

/// Table 3 / Table 4, "Neuro" columns (mass tripled at t = 4 s).
inline constexpr std::array<Row, 6> kNeuroPayloadStep = {{
    {trajectory::Kind::kLinear, {0.0707, 0.0708, 1.6099, 0.6635}, {1.0270, 1.0270, 5.0010, 5.1986}},
    {trajectory::Kind::kCircular, {0.2766, 0.0720, 1.6101, 0.7076}, {2.0, 1.0562, 5.0010, 5.4796}},
    {trajectory::Kind::kHelical, {0.0934, 0.0018, 0.0029, 0.1899}, {1.0, 0.1207, 0.1582, 1.0033}},
    {trajectory::Kind::kCyclicHelical, {0.1067, 0.0126, 0.0046, 0.2715}, {1.0, 0.2060, 0.1591, 1.0006}},
    {trajectory::Kind::kLemniscate, {0.0902, 0.003, 0.0010, 0.1589}, {1.0, 0.0614, 0.0913, 1.0}},
    {trajectory::Kind::kHelicalLemniscate, {0.0923, 0.0018, 0.0034, 0.1956}, {1.0, 0.1128, 0.1322, 1.0}},
}};

/// Table 5 / Table 6, "PID" columns (wind step at t = 4 s).
inline constexpr std::array<Row, 6> kPidWindStep = {{
    {trajectory::Kind::kLinear, {0.0707, 0.0708, 2.1214, 1.0130}, {1.0270, 1.0270, 5.0010, 5.1986}},
    {trajectory::Kind::kCircular, {0.8612, 0.2596, 2.2711, 1.6014}, {2.0, 1.1864, 5.0010, 5.4796}},
    {trajectory::Kind::kHelical, {0.4850, 0.2009, 0.2847, 0.8666}, {1.4086, 0.9557, 1.4093, 1.6068}},
    {trajectory::Kind::kCyclicHelical, {0.3435, 0.2000, 0.2596, 0.8084}, {1.0948, 1.0506, 1.5356, 1.6874}},
    {trajectory::Kind::kLemniscate, {0.1928, 0.0335, 0.3036, 0.6008}, {1.0, 0.5375, 1.6160, 1.6166}},
    {trajectory::Kind::kHelicalLemniscate, {0.2614, 0.0695, 0.2460, 0.6903}, {1.0582, 0.7613, 1.3190, 1.3371}},
}};

/// Table 5 / Table 6, "Neuro" columns (wind step at t = 4 s).
inline constexpr std::array<Row, 6> kNeuroWindStep = {{
    {trajectory::Kind::kLinear, {0.0707, 0.0708, 1.6163, 0.6730}, {1.0270, 1.0270, 5.0010, 5.1986}},
    {trajectory::Kind::kCircular, {0.2805, 0.0739, 1.6186, 0.7591}, {2.0, 1.0562, 5.0010, 5.4796}},
    {trajectory::Kind::kHelical, {0.0951, 0.0042, 0.0048, 0.2181}, {1.0, 0.1834, 0.1582, 1.0033}},
    {trajectory::Kind::kCyclicHelical, {0.1053, 0.0132, 0.0069, 0.2746}, {1.0, 0.2060, 0.1591, 1.0006}},
    {trajectory::Kind::kLemniscate, {0.0911, 0.0011, 0.0005, 0.1748}, {1.0, 0.1035, 0.0710, 1.0}},
    {trajectory::Kind::kHelicalLemniscate, {0.0940, 0.0032, 0.0010, 0.2015}, {1.0, 0.1228, 0.0771, 1.0}},
}};

/// The paper's row for a trajectory in one of the tables above.
inline const Row* find_row(const std::array<Row, 6>& table, trajectory::Kind kind) {
  for (const Row& r : table) {
    if (r.kind == kind) return &r;
  }
  return nullptr;
}

/// The tolerance issue 2 sets: +-10 %, or +-0.002 absolute where the paper's value is < 0.02.
inline bool within_paper_tolerance(double ours, double paper) {
  const double tol = paper < 0.02 ? 0.002 : 0.10 * paper;
  return ours >= paper - tol && ours <= paper + tol;
}

}  // namespace windhover::paper
