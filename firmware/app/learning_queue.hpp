// The hand-off between the flight task's control part and its learning part: a fixed-depth
// queue of one producer (the control part, e.g. the timer interrupt) and one consumer (the
// learning part, e.g. the main loop it pre-empts), on one core.
//
// Each side writes only its own index (push() head_, pop() tail_) and a slot is written
// before head_ moves past it and read (copied out) before tail_ moves past it, with a compiler
// fence between (std::atomic_signal_fence: the ordering an interrupt on the same core sees,
// as a signal handler does). A full queue refuses the push: the caller drops that period's
// job and counts it. No allocation; the depth is a type parameter.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace windhover::app {

template <typename T, std::size_t Depth>
class LearningQueue {
  // The 8-bit indices wrap at 256: a power of two keeps index % Depth continuous across it.
  static_assert(Depth >= 1 && Depth <= 128 && (Depth & (Depth - 1)) == 0,
                "a queue of 1, 2, 4, ... 128 jobs");

 public:
  /// The producer: false (and nothing written) when Depth jobs are waiting.
  bool push(const T& job) noexcept {
    const std::uint8_t h = head_;
    if (static_cast<std::uint8_t>(h - tail_) >= Depth) return false;
    slots_[h % Depth] = job;
    std::atomic_signal_fence(std::memory_order_release);
    head_ = static_cast<std::uint8_t>(h + 1u);
    return true;
  }
  /// The consumer: the oldest job copied into out, its slot freed; false if none.
  bool pop(T& out) noexcept {
    const std::uint8_t t = tail_;
    if (t == head_) return false;
    std::atomic_signal_fence(std::memory_order_acquire);
    out = slots_[t % Depth];
    std::atomic_signal_fence(std::memory_order_release);
    tail_ = static_cast<std::uint8_t>(t + 1u);
    return true;
  }
  [[nodiscard]] std::size_t size() const noexcept {
    return static_cast<std::uint8_t>(head_ - tail_);
  }
  [[nodiscard]] bool empty() const noexcept { return size() == 0; }
  static constexpr std::size_t depth() noexcept { return Depth; }

 private:
  std::array<T, Depth> slots_{};
  volatile std::uint8_t head_ = 0;  ///< written by push() only
  volatile std::uint8_t tail_ = 0;  ///< written by pop() only
};

}  // namespace windhover::app
