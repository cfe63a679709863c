#include "hal/mem/memory_bus.hpp"

namespace windhover::hal {

SendStatus MemoryBus::Port::send(const CanFrame& frame) noexcept {
  if (bus_ == nullptr) return SendStatus::kBusError;
  bus_->deliver(frame, index_);
  return SendStatus::kOk;
}

bool MemoryBus::Port::receive(ReceivedFrame& out) noexcept {
  if (count_ == 0) return false;
  out = queue_[head_];
  head_ = (head_ + 1) % kQueueDepth;
  --count_;
  return true;
}

void MemoryBus::Port::push(const ReceivedFrame& f) noexcept {
  if (count_ == kQueueDepth) {
    ++overflows_;
    return;
  }
  queue_[(head_ + count_) % kQueueDepth] = f;
  ++count_;
}

MemoryBus::Port* MemoryBus::attach() noexcept {
  if (attached_ == kMaxPorts) return nullptr;
  Port& p = ports_[attached_];
  p.bus_ = this;
  p.index_ = attached_;
  ++attached_;
  return &p;
}

void MemoryBus::deliver(const CanFrame& frame, std::size_t sender) noexcept {
  const ReceivedFrame rf{frame, clock_.now_us()};
  ++frames_sent_;
  if (observer_ != nullptr) observer_->on_frame(rf, sender);
  for (std::size_t i = 0; i < attached_; ++i) {
    if (i != sender) ports_[i].push(rf);
  }
}

}  // namespace windhover::hal
