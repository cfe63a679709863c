#include "tools/lib/pil/image_path.hpp"
#include "tools/lib/io/input_file.hpp"

#include <filesystem>
#include <fstream>
#include <system_error>

namespace windhover::tools {

namespace fs = std::filesystem;

std::string default_image_path(std::string_view target, ImageKind kind) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const std::string preset = "build-" + std::string(target);
  const char* elf = kind == ImageKind::kFlight ? "windhover-fw.elf" : "windhover-wcet-image.elf";
  // <root>/build/bin/<program> -> <root>/build-cortex-m7/bin/<elf>
  return (exe.parent_path().parent_path().parent_path() / preset / "bin" / elf).string();
}

std::string image_problem(const std::string& path, std::string_view target) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    return "no such image (build it: cmake --build --preset " + std::string(target) + ")";
  }
  if (std::string error; !check_input_file(path, InputKind::kImage, error)) {
    return error.rfind(path + ": ", 0) == 0 ? error.substr(path.size() + 2) : error;
  }
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {};
  if (!in.read(magic, sizeof magic) || std::string(magic, sizeof magic) != "\x7f" "ELF") return "not an ELF file";
  return {};
}

}  // namespace windhover::tools
