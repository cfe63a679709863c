// The hand-off between the flight task's control part and its learning part: a fixed-depth
// queue of one producer (the control part, e.g. the timer interrupt) and one consumer (the
// learning part, e.g. the main loop it pre-empts), on one core.
//
// Each side writes only its own index (commit() head_, release() tail_): a slot is filled in
// place (claim()) before head_ moves past it and used in place (front()) before tail_ moves past
// it, with a compiler fence between (std::atomic_signal_fence: the ordering an interrupt on the
// same core sees, as a signal handler does). The job being learnt keeps its slot until release().
// A full queue gives no slot: the caller drops that period's job and counts it. No allocation;
// the depth is a type parameter.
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
  /// The producer: the next free slot to fill, or null when Depth jobs hold slots.
  T* claim() noexcept {
    const std::uint8_t h = head_;
    if (static_cast<std::uint8_t>(h - tail_) >= Depth) return nullptr;
    return &slots_[h % Depth];
  }
  /// The producer: the claimed slot is filled; it becomes the newest job.
  void commit() noexcept {
    std::atomic_signal_fence(std::memory_order_release);
    head_ = static_cast<std::uint8_t>(head_ + 1u);
  }
  /// The consumer: the oldest job, in its slot (it stays until release()), or null if none.
  const T* front() const noexcept {
    const std::uint8_t t = tail_;
    if (t == head_) return nullptr;
    std::atomic_signal_fence(std::memory_order_acquire);
    return &slots_[t % Depth];
  }
  /// The consumer: done with front(); its slot is free.
  void release() noexcept {
    std::atomic_signal_fence(std::memory_order_release);
    tail_ = static_cast<std::uint8_t>(tail_ + 1u);
  }
  [[nodiscard]] std::size_t size() const noexcept {
    return static_cast<std::uint8_t>(head_ - tail_);
  }
  [[nodiscard]] bool empty() const noexcept { return size() == 0; }
  static constexpr std::size_t depth() noexcept { return Depth; }

 private:
  std::array<T, Depth> slots_{};
  volatile std::uint8_t head_ = 0;  ///< written by commit() only
  volatile std::uint8_t tail_ = 0;  ///< written by release() only
};

}  // namespace windhover::app
