// Per-tick CSV log of a SITL flight: true state, reference, controller internals, commands.
#pragma once

#include <cstdio>
#include <string>

#include "tools/lib/runner/lockstep_flight.hpp"

namespace windhover::tools {

class CsvLog final : public RunObserver {
 public:
  /// Writes under a temporary name (output_file.hpp); close() renames it to path.
  explicit CsvLog(const std::string& path);
  /// Without a successful close(): removes the unfinished file.
  ~CsvLog() override;
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  [[nodiscard]] bool ok() const noexcept { return f_ != nullptr && !failed_; }
  void on_tick(const TickRecord& r) override;
  /// Flushes, closes and renames the file to its path; false (and no file) if any write
  /// failed, with the reason in error().
  bool close();
  [[nodiscard]] const std::string& error() const noexcept { return error_; }

  /// The header line (column names with units), without the newline.
  static const char* header();

 private:
  std::string path_;
  std::string partial_;
  std::FILE* f_ = nullptr;
  bool failed_ = false;
  int errno_ = 0;
  std::string error_;
};

}  // namespace windhover::tools
