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
  unsigned char head[20] = {};
  if (!in.read(reinterpret_cast<char*>(head), sizeof head) || std::string(reinterpret_cast<char*>(head), 4) != "\x7f" "ELF") {
    return "not an ELF file";
  }
  // ELFCLASS32, little-endian, an executable for EM_ARM (40): anything else would only make
  // QEMU print its registers or spin.
  if (head[4] != 1 || head[5] != 1 || head[16] != 2 || head[17] != 0 || head[18] != 40 || head[19] != 0) {
    return "not a 32-bit little-endian ARM executable (ELF header)";
  }
  return {};
}

}  // namespace windhover::tools
