#include "hal/socketcan/socketcan_port.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <net/if_arp.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace windhover::hal::socketcan {
namespace {

std::uint64_t to_us(const timespec& ts) noexcept {
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000u +
         static_cast<std::uint64_t>(ts.tv_nsec) / 1000u;
}

std::string errno_text(int err) { return std::string(std::strerror(err)); }

std::string open_error(const std::string& iface, const std::string& what, int err) {
  return "cannot use CAN interface '" + iface + "': " + what + " (" + errno_text(err) + ")";
}

timespec to_timespec(std::int64_t us) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(us / 1'000'000);
  ts.tv_nsec = static_cast<long>((us % 1'000'000) * 1000);
  return ts;
}

WaitResult poll_for(int fd, short events, std::int64_t timeout_us) noexcept {
  pollfd p{};
  p.fd = fd;
  p.events = events;
  // ppoll takes a timespec, so microsecond timeouts are not rounded up to milliseconds.
  const timespec ts = to_timespec(timeout_us < 0 ? 0 : timeout_us);
  const int n = ::ppoll(&p, 1, timeout_us < 0 ? nullptr : &ts, nullptr);
  if (n < 0) return errno == EINTR ? WaitResult::kInterrupted : WaitResult::kError;
  if (n == 0) return WaitResult::kTimeout;
  if ((p.revents & (POLLERR | POLLNVAL)) != 0) return WaitResult::kError;
  return WaitResult::kReadable;
}

}  // namespace

std::uint64_t monotonic_now_us() noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return to_us(ts);
}

std::uint64_t realtime_now_us() noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return to_us(ts);
}

SocketCanPort::OpenResult SocketCanPort::open(const Options& opt) {
  OpenResult r;
  if (opt.iface.empty() || opt.iface.size() >= IFNAMSIZ) {
    r.error = "bad CAN interface name '" + opt.iface + "' (1 to " +
              std::to_string(IFNAMSIZ - 1) + " characters)";
    return r;
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int err = errno;
    if (err == EAFNOSUPPORT || err == EPROTONOSUPPORT || err == EINVAL) {
      r.error = "this kernel has no SocketCAN support (socket(AF_CAN, SOCK_RAW, CAN_RAW): " +
                errno_text(err) +
                "); load the can and can_raw modules, or run under user-mode Linux with "
                "tools/uml/run-in-uml.sh";
    } else {
      r.error = open_error(opt.iface, "socket(AF_CAN) failed", err);
    }
    return r;
  }
  // From here on the port owns fd and closes it if open() gives up.
  std::unique_ptr<SocketCanPort> port(new SocketCanPort(fd, opt.iface));

  ifreq ifr{};
  std::memcpy(ifr.ifr_name, opt.iface.c_str(), opt.iface.size() + 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    const int err = errno;
    if (err == ENODEV) {
      r.error = "CAN interface '" + opt.iface + "' does not exist; create a virtual one with "
                "`ip link add dev " + opt.iface + " type vcan && ip link set up " + opt.iface +
                "` (needs the vcan module and CAP_NET_ADMIN)";
    } else {
      r.error = open_error(opt.iface, "SIOCGIFINDEX failed", err);
    }
    return r;
  }
  const int ifindex = ifr.ifr_ifindex;
  if (::ioctl(fd, SIOCGIFHWADDR, &ifr) == 0 && ifr.ifr_hwaddr.sa_family != ARPHRD_CAN) {
    r.error = "interface '" + opt.iface + "' is not a CAN interface (link type " +
              std::to_string(ifr.ifr_hwaddr.sa_family) + ")";
    return r;
  }
  if (::ioctl(fd, SIOCGIFFLAGS, &ifr) == 0 && (ifr.ifr_flags & IFF_UP) == 0) {
    r.error = "CAN interface '" + opt.iface + "' is down; bring it up with `ip link set up " +
              opt.iface + "`";
    return r;
  }

  // Filters before bind: bind registers them with the interface in one go.
  std::vector<can_filter> filters;
  for (const Filter& f : opt.filters) {
    can_filter cf{};
    const std::uint32_t id_mask = f.extended ? CAN_EFF_MASK : CAN_SFF_MASK;
    cf.can_id = (f.id & id_mask) | (f.extended ? CAN_EFF_FLAG : 0u);
    // EFF and RTR in the mask: the frame's kind must match and remote frames never pass.
    cf.can_mask = (f.mask & id_mask) | CAN_EFF_FLAG | CAN_RTR_FLAG;
    filters.push_back(cf);
  }
  if (!opt.filters.empty() &&
      ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                   static_cast<socklen_t>(filters.size() * sizeof(can_filter))) < 0) {
    r.error = open_error(opt.iface, "CAN_RAW_FILTER failed", errno);
    return r;
  }
  const can_err_mask_t err_mask = opt.error_mask & CAN_ERR_MASK;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) < 0) {
    r.error = open_error(opt.iface, "CAN_RAW_ERR_FILTER failed", errno);
    return r;
  }
  const int own = opt.observe_own_frames ? 1 : 0;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof(own)) < 0) {
    r.error = open_error(opt.iface, "CAN_RAW_RECV_OWN_MSGS failed", errno);
    return r;
  }
  const int one = 1;
  if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &one, sizeof(one)) < 0) {
    r.error = open_error(opt.iface, "SO_TIMESTAMP failed", errno);
    return r;
  }
  if (::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof(one)) < 0) {
    r.error = open_error(opt.iface, "SO_RXQ_OVFL failed", errno);
    return r;
  }
  if (opt.receive_buffer_bytes > 0 &&
      ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &opt.receive_buffer_bytes,
                   sizeof(opt.receive_buffer_bytes)) < 0) {
    r.error = open_error(opt.iface, "SO_RCVBUF failed", errno);
    return r;
  }

  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) < 0) {
    r.error = open_error(opt.iface, "bind failed", errno);
    return r;
  }
  r.port = std::move(port);
  return r;
}

SocketCanPort::~SocketCanPort() {
  if (fd_ >= 0) ::close(fd_);
}

SendStatus SocketCanPort::send(const CanFrame& frame) noexcept {
  if (stats_.bus_off && !frame.error) {
    ++stats_.send_refused_bus_off;
    return SendStatus::kBusError;
  }
  can_frame cf{};
  if (frame.error) {
    cf.can_id = (frame.id & CAN_ERR_MASK) | CAN_ERR_FLAG;
  } else if (frame.extended) {
    cf.can_id = (frame.id & CAN_EFF_MASK) | CAN_EFF_FLAG;
  } else {
    cf.can_id = frame.id & CAN_SFF_MASK;
  }
  if (frame.remote) cf.can_id |= CAN_RTR_FLAG;
  cf.len = frame.len > CAN_MAX_DLEN ? static_cast<std::uint8_t>(CAN_MAX_DLEN) : frame.len;
  std::memcpy(cf.data, frame.data.data(), sizeof(cf.data));
  const ssize_t n = ::write(fd_, &cf, sizeof(cf));
  if (n == static_cast<ssize_t>(sizeof(cf))) {
    ++stats_.frames_sent;
    return SendStatus::kOk;
  }
  const int err = n < 0 ? errno : EIO;
  stats_.last_errno = err;
  if (err == EAGAIN || err == EWOULDBLOCK || err == ENOBUFS) {
    ++stats_.send_queue_full;
    return SendStatus::kQueueFull;
  }
  ++stats_.send_errors;
  return SendStatus::kBusError;
}

void SocketCanPort::account_error_frame(const CanFrame& f) noexcept {
  ++stats_.error_frames;
  stats_.last_error_class = f.id;
  if ((f.id & kErrBusOff) != 0) {
    if (!stats_.bus_off) ++stats_.bus_off_events;
    stats_.bus_off = true;
  }
  if ((f.id & kErrRestarted) != 0) {
    ++stats_.restarts;
    stats_.bus_off = false;
  }
  if ((f.id & kErrController) != 0) ++stats_.controller_problems;
  if ((f.id & (kErrProtocol | kErrBusError)) != 0) ++stats_.protocol_errors;
  if ((f.id & (kErrTxTimeout | kErrLostArbitration | kErrTransceiver | kErrNoAck)) != 0) {
    ++stats_.other_errors;
  }
}

bool SocketCanPort::receive(ReceivedFrame& out) noexcept {
  for (;;) {
    can_frame cf{};
    iovec iov{&cf, sizeof(cf)};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timeval)) + CMSG_SPACE(sizeof(std::uint32_t))];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof(control);
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) return false;
      if (errno == EINTR) continue;
      stats_.last_errno = errno;
      ++stats_.receive_errors;
      return false;
    }
    if (n != static_cast<ssize_t>(sizeof(cf)) || cf.len > CAN_MAX_DLEN) {
      ++stats_.malformed;
      continue;
    }
    std::uint64_t stamp_rt_us = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SCM_TIMESTAMP) {
        timeval tv{};
        std::memcpy(&tv, CMSG_DATA(c), sizeof(tv));
        stamp_rt_us = static_cast<std::uint64_t>(tv.tv_sec) * 1'000'000u +
                      static_cast<std::uint64_t>(tv.tv_usec);
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        // The kernel reports the socket's cumulative drop count; count what is new.
        std::uint32_t drops = 0;
        std::memcpy(&drops, CMSG_DATA(c), sizeof(drops));
        stats_.kernel_drops += static_cast<std::uint32_t>(drops - last_drop_count_);
        last_drop_count_ = drops;
      }
    }
    const std::uint64_t now_rt = realtime_now_us();
    const std::uint64_t now_mono = monotonic_now_us();
    if (stamp_rt_us == 0) stamp_rt_us = now_rt;  // no stamp: the read time is the best left
    // Same instant on the monotonic clock: subtract the age the frame has now.
    const std::uint64_t age_us = now_rt > stamp_rt_us ? now_rt - stamp_rt_us : 0;
    const std::uint64_t stamp_mono_us = now_mono > age_us ? now_mono - age_us : 0;

    CanFrame f;
    f.error = (cf.can_id & CAN_ERR_FLAG) != 0;
    f.extended = !f.error && (cf.can_id & CAN_EFF_FLAG) != 0;
    f.remote = !f.error && (cf.can_id & CAN_RTR_FLAG) != 0;
    f.id = f.error ? (cf.can_id & CAN_ERR_MASK)
                   : (cf.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK));
    f.len = cf.len;
    std::memcpy(f.data.data(), cf.data, f.data.size());

    const bool own = (msg.msg_flags & MSG_CONFIRM) != 0;
    if (observer_ != nullptr) {
      observer_->on_frame({f, stamp_rt_us}, own ? kOwnFrame : kOtherNode);
    }
    if (own) {
      ++stats_.own_frames_seen;
      continue;
    }
    if (f.error) account_error_frame(f);
    else ++stats_.frames_received;
    last_realtime_us_ = stamp_rt_us;
    out.frame = f;
    out.timestamp_us = stamp_mono_us;
    return true;
  }
}

WaitResult SocketCanPort::wait_readable(std::int64_t timeout_us) noexcept {
  return poll_for(fd_, POLLIN, timeout_us);
}

WaitResult SocketCanPort::wait_writable(std::int64_t timeout_us) noexcept {
  return poll_for(fd_, POLLOUT, timeout_us);
}

}  // namespace windhover::hal::socketcan
