#include "tools/lib/canproc/queued_port.hpp"

namespace windhover::tools {

void QueuedPort::push(const hal::ReceivedFrame& rf) noexcept {
  if (count_ == kDepth) {
    ++overflows_;
    return;
  }
  queue_[(head_ + count_) % kDepth] = rf;
  ++count_;
}

bool QueuedPort::receive(hal::ReceivedFrame& out) noexcept {
  if (count_ == 0) return false;
  out = queue_[head_];
  head_ = (head_ + 1) % kDepth;
  --count_;
  if (restamp_ != nullptr) out.timestamp_us = restamp_->now_us();
  return true;
}

}  // namespace windhover::tools
