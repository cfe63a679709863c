// A first-in first-out queue of fixed capacity N (a ring over std::array): the estimator's
// IMU delay line and its measurement buffers. No heap; push on a full queue is refused.
#pragma once

#include <array>
#include <cstddef>

namespace windhover::nav {

template <class T, std::size_t N>
class FixedQueue {
  static_assert(N > 0, "a queue holds at least one element");

 public:
  [[nodiscard]] static constexpr std::size_t capacity() noexcept { return N; }
  [[nodiscard]] constexpr std::size_t size() const noexcept { return size_; }
  [[nodiscard]] constexpr bool empty() const noexcept { return size_ == 0; }
  [[nodiscard]] constexpr bool full() const noexcept { return size_ == N; }

  /// false (and nothing changed) when full.
  constexpr bool push(const T& v) noexcept {
    if (full()) return false;
    items_[(head_ + size_) % N] = v;
    ++size_;
    return true;
  }
  /// The oldest element; the queue must not be empty.
  [[nodiscard]] constexpr const T& front() const noexcept { return items_[head_]; }
  /// The i-th oldest element, i < size().
  [[nodiscard]] constexpr const T& at(std::size_t i) const noexcept { return items_[(head_ + i) % N]; }
  [[nodiscard]] constexpr const T& back() const noexcept { return at(size_ - 1); }
  constexpr void pop() noexcept {
    if (empty()) return;
    head_ = (head_ + 1) % N;
    --size_;
  }
  constexpr void clear() noexcept { head_ = 0; size_ = 0; }

 private:
  std::array<T, N> items_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace windhover::nav
