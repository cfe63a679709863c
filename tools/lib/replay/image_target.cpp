#include "tools/lib/replay/image_target.hpp"

#include <chrono>
#include <utility>

#include "hal/slcan/slcan_port.hpp"
#include "tools/lib/pil/pil_flight.hpp"

namespace windhover::tools {

namespace {
double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

ImageTarget::ImageTarget(const app::FlightConfig& config, QemuOptions qemu, double tick_timeout_s)
    : qemu_(std::move(qemu)), tick_timeout_s_(tick_timeout_s) {
  qemu_.image_args = image_args(config);
}

bool ImageTarget::start(std::string& error) {
  started_s_ = now_s();
  return link_.start(qemu_, error);
}

bool ImageTarget::step(const std::vector<hal::ReceivedFrame>& in, std::vector<hal::CanFrame>& sent,
                       std::string& error) {
  burst_.clear();
  for (const hal::ReceivedFrame& rf : in) {
    if (rf.frame.error) {
      ++undelivered_;
      continue;
    }
    burst_.push_back(rf.frame);
  }
  largest_burst_ = std::max(largest_burst_, burst_.size());
  if (burst_.size() > hal::SlcanPort::kRxCapacity) {
    error = std::to_string(burst_.size()) + " frames in one tick; the image's SLCAN receive ring holds " +
            std::to_string(hal::SlcanPort::kRxCapacity) + ", so it would not see the tick the host replay sees";
    return false;
  }
  return link_.tick(burst_, sent, tick_timeout_s_, error);
}

bool ImageTarget::finish(app::FlightCounters& c, std::string& error) {
  const bool ok = link_.close(30.0, error);
  wall_s_ = now_s() - started_s_;
  if (!ok) return false;
  const auto& m = link_.counters();
  const auto get = [&](const char* key) -> std::uint64_t {
    const auto it = m.find(key);
    return it == m.end() ? 0 : it->second;
  };
  c.snapshots = get("snapshots");
  c.missed_snapshots = get("missed_snapshots");
  c.rejected_frames = get("rejected_frames");
  c.foreign_frames = get("foreign_frames");
  c.tilt_singular = get("tilt_singular");
  c.roll_guarded = get("roll_guarded");
  c.pitch_guarded = get("pitch_guarded");
  c.saturated_rotors = get("saturated_rotors");
  c.clipped_commands = get("clipped_commands");
  c.send_failures = get("send_failures");
  if (get("slcan_rx_overflows") != 0) {
    error = "the image's SLCAN receive ring overflowed (" + std::to_string(get("slcan_rx_overflows")) +
            " frames dropped; the largest tick had " + std::to_string(largest_burst_) +
            " frames): it did not see the trace the host replay saw";
    return false;
  }
  return true;
}

}  // namespace windhover::tools
