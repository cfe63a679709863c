#include "tools/lib/canproc/bus_errors.hpp"

namespace windhover::tools {

void BusErrorReporter::on_error_frame(const hal::CanFrame& f) noexcept {
  if (!f.error) return;
  if (errors_ == 0) {
    std::fprintf(out_, "%s: error frame on %s (class 0x%03X); counting them from here on\n",
                 program_, iface_.c_str(), static_cast<unsigned>(f.id));
  }
  ++errors_;
  if ((f.id & kErrClassBusOff) != 0 && !bus_off_) {
    bus_off_ = true;
    ++bus_off_events_;
    std::fprintf(out_, "%s: %s is bus-off: the controller may not transmit, sends are refused "
                 "until it restarts\n", program_, iface_.c_str());
  }
  if ((f.id & kErrClassRestarted) != 0) {
    bus_off_ = false;
    ++restarts_;
    std::fprintf(out_, "%s: %s restarted after bus-off; sending again\n", program_, iface_.c_str());
  }
  std::fflush(out_);
}

}  // namespace windhover::tools
