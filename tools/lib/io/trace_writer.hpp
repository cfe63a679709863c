// Writes every frame on a bus to a candump log file (BusObserver -> CandumpWriter).
#pragma once

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>
#include <string_view>

#include "hal/bus_observer.hpp"
#include "tools/lib/io/candump_log.hpp"
#include "tools/lib/io/output_file.hpp"

namespace windhover::tools {

class TraceWriter final : public hal::BusObserver {
 public:
  enum class Naming {
    kOnClose,  ///< written under a temporary name, renamed to path by a successful close()
    kLive,     ///< written under path as it goes (a live log, e.g. windhover-fc --log)
  };
  TraceWriter(const std::string& path, std::string iface, Naming naming = Naming::kOnClose)
      : path_(path),
        partial_(naming == Naming::kLive ? path : partial_name(path)),
        file_(partial_, std::ios::out | std::ios::trunc),
        open_errno_(file_.is_open() ? 0 : errno),
        writer_(file_),
        iface_(std::move(iface)) {}
  /// Without a successful close(): an unfinished temporary file is removed.
  ~TraceWriter() override {
    if (file_.is_open()) {
      file_.close();
      discard_file(partial_, path_);
    }
  }
  TraceWriter(const TraceWriter&) = delete;
  TraceWriter& operator=(const TraceWriter&) = delete;

  [[nodiscard]] bool ok() const { return file_.good(); }
  /// Why the file cannot be opened or written (after ok() or close() said false).
  [[nodiscard]] std::string error() const {
    if (!error_.empty()) return error_;
    return path_ + ": " + std::strerror(open_errno_ != 0 ? open_errno_ : EIO);
  }
  /// A comment line (`# text`), e.g. the scenario header; false if text cannot be one line.
  bool comment(std::string_view text) { return writer_.write_comment(text); }
  void on_frame(const hal::ReceivedFrame& f, std::size_t) noexcept override {
    if (!writer_.write(f.timestamp_us, iface_, f.frame)) ++unwritable_;
  }
  /// Flushes and closes; false if any write failed or a frame could not be written.
  /// Renames the temporary file to path on success, removes it on failure.
  bool close() {
    if (!file_.is_open()) return false;
    file_.close();
    if (file_.fail() || unwritable_ != 0) {
      discard_file(partial_, path_);
      error_ = path_ + (unwritable_ != 0 ? ": a frame could not be written" : ": write error");
      return false;
    }
    return publish_file(partial_, path_, error_);
  }
  [[nodiscard]] std::size_t lines() const noexcept { return writer_.lines_written(); }

 private:
  std::string path_;
  std::string partial_;
  std::ofstream file_;
  int open_errno_ = 0;
  std::string error_;
  CandumpWriter writer_;
  std::string iface_;
  std::size_t unwritable_ = 0;
};

}  // namespace windhover::tools
