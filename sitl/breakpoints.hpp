// Piecewise-linear breakpoint tables (the payload and wind profiles of scenario files):
// linear between breakpoints, the first and last values held outside.
#pragma once

#include <array>
#include <cstddef>

namespace windhover::sitl {

/// The value at time t [s] of the first `count` entries of table (clamped to N), each an entry
/// with `t_s` (increasing) and the member `value`; 0 for an empty table. Equal times step.
template <class Entry, std::size_t N>
double interpolate_breakpoints(const std::array<Entry, N>& table, std::size_t count,
                               double Entry::*value, double t) noexcept {
  const std::size_t n = count < N ? count : N;
  if (n == 0) return 0.0;
  if (t <= table[0].t_s) return table[0].*value;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Entry& a = table[i];
    const Entry& b = table[i + 1];
    if (t < b.t_s) {
      const double h = b.t_s - a.t_s;
      return h > 0.0 ? a.*value + (t - a.t_s) / h * (b.*value - a.*value) : b.*value;
    }
  }
  return table[n - 1].*value;
}

}  // namespace windhover::sitl
