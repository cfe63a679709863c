#include "tools/lib/cli/checks.hpp"

#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <sstream>
#include <string>

namespace windhover::tools {

CLI::Validator finite_range(double lo, double hi) {
  std::ostringstream range;
  range << "[" << lo << ", " << hi << "]";
  // CLI::Range alone admits "nan" (every comparison with NaN is false).
  return CLI::Validator(
      [lo, hi, r = range.str()](std::string& text) {
        double v = 0.0;
        const char* end = text.data() + text.size();
        const auto parsed = std::from_chars(text.data(), end, v);
        if (parsed.ec == std::errc::result_out_of_range) return "\"" + text + "\" is not in " + r;
        if (parsed.ec != std::errc() || parsed.ptr != end || std::isnan(v)) {
          return "\"" + text + "\" is not a number";
        }
        if (!(v >= lo && v <= hi)) return "\"" + text + "\" is not in " + r;
        return std::string();
      },
      "NUMBER in " + range.str());
}

CLI::Validator whole_number(std::uint64_t lo, std::uint64_t hi) {
  const std::string r = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, r](std::string& text) {
        std::uint64_t v = 0;
        const char* end = text.data() + text.size();
        const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        const auto parsed = std::from_chars(text.data(), end, v);
        if (!digits) return "\"" + text + "\" is not a whole number";
        if (parsed.ec != std::errc() || v < lo || v > hi) return "\"" + text + "\" is not in " + r;
        // Decimal from here on: CLI11 would read a leading 0 as octal.
        text = std::to_string(v);
        return std::string();
      },
      "INT in " + r);
}

CLI::Validator int_range(long long lo, long long hi) {
  const std::string r = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, r](std::string& text) {
        long long v = 0;
        const char* end = text.data() + text.size();
        const std::size_t first = !text.empty() && text[0] == '-' ? 1 : 0;
        const bool digits = text.size() > first && text.find_first_not_of("0123456789", first) == std::string::npos;
        if (!digits) return "\"" + text + "\" is not a whole number";
        const auto parsed = std::from_chars(text.data(), end, v);
        if (parsed.ec != std::errc() || v < lo || v > hi) return "\"" + text + "\" is not in " + r;
        text = std::to_string(v);
        return std::string();
      },
      "INT in " + r);
}

CLI::Validator file_name() {
  return CLI::Validator([](const std::string& s) { return s.empty() ? std::string("empty file name") : std::string(); },
                        "FILE");
}

CLI::Validator iface_name() {
  return CLI::Validator(
      [](const std::string& s) {
        if (s.empty()) return std::string("empty interface name");
        if (s.size() > 15) return "\"" + s + "\" is not an interface name (1 to 15 characters)";
        if (s.find_first_of("/ \t\n") != std::string::npos) return "\"" + s + "\" is not an interface name";
        return std::string();
      },
      "IFACE");
}

}  // namespace windhover::tools
