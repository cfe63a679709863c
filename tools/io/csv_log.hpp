// Per-tick CSV log of a SITL flight: true state, reference, controller internals, commands.
#pragma once

#include <cstdio>
#include <string>

#include "tools/runner/lockstep_flight.hpp"

namespace windhover::tools {

class CsvLog final : public RunObserver {
 public:
  explicit CsvLog(const std::string& path);
  ~CsvLog() override;
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  [[nodiscard]] bool ok() const noexcept { return f_ != nullptr && !failed_; }
  void on_tick(const TickRecord& r) override;
  /// Flushes and closes; false if any write failed.
  bool close();

  /// The header line (column names with units), without the newline.
  static const char* header();

 private:
  std::FILE* f_ = nullptr;
  bool failed_ = false;
};

}  // namespace windhover::tools
