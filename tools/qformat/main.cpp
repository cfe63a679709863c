// windhover-qformat: the table of the Q formats and saturating integer conversions of
// firmware/math, as Markdown. Every number is computed from the types' constexpr traits or by
// calling the conversion itself, so docs/fixed-point.md cannot drift from the code.
//
//   windhover-qformat                      print the table
//   windhover-qformat --check FILE         exit 1 if FILE's marked block is not the table
//   windhover-qformat --update FILE        replace FILE's marked block with the table

#include <cstdio>
#include <fstream>
#include <string>

#include "tools/lib/io/output_file.hpp"
#include "tools/lib/report/marked_block.hpp"
#include "tools/lib/report/qformat_table.hpp"
#include "tools/qformat/options.hpp"

namespace {

constexpr const char* kProgram = "windhover-qformat";
constexpr const char* kBegin = "<!-- BEGIN windhover-qformat (generated, do not edit) -->";
constexpr const char* kEnd = "<!-- END windhover-qformat -->";

}  // namespace

int main(int argc, char** argv) {
  windhover::tools::QformatOptions o;
  if (const auto p = windhover::tools::parse_qformat_options(argc, argv, o); !p.run) {
    return windhover::tools::finish(p);
  }
  const std::string& check_path = o.check_path;
  const std::string& update_path = o.update_path;

  const std::string body = "\n" + windhover::tools::qformat_table() + "\n";
  if (check_path.empty() && update_path.empty()) {
    std::fputs(windhover::tools::qformat_table().c_str(), stdout);
    return windhover::tools::stdout_ok(kProgram) ? 0 : 2;
  }
  const std::string& path = check_path.empty() ? update_path : check_path;
  std::string text;
  std::size_t b = 0;
  std::size_t e = 0;
  std::string why;
  if (!windhover::tools::read_text_file(path, text, why)) {
    std::fprintf(stderr, "windhover-qformat: cannot read %s: %s\n", path.c_str(), why.c_str());
    return 2;
  }
  if (!windhover::tools::find_marked_block(text, kBegin, kEnd, b, e)) {
    std::fprintf(stderr, "windhover-qformat: %s has no block between the lines '%s' and '%s'\n",
                 path.c_str(), kBegin, kEnd);
    return 2;
  }
  if (!check_path.empty()) {
    if (text.compare(b, e - b, body) == 0) {
      std::printf("windhover-qformat: %s is up to date\n", path.c_str());
      return windhover::tools::stdout_ok(kProgram) ? 0 : 2;
    }
    std::fprintf(stderr,
                 "windhover-qformat: the table in %s differs from the code.\n"
                 "Regenerate it with: windhover-qformat --update %s\nExpected:\n%s",
                 path.c_str(), path.c_str(), body.c_str());
    return 1;
  }
  text.replace(b, e - b, body);
  // Written beside FILE and renamed over it when complete: a failed write leaves FILE as it was.
  const std::string partial = windhover::tools::partial_name(path);
  std::ofstream out(partial, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  std::string failure = path + ": write error";
  if (!out) {
    windhover::tools::discard_file(partial, path);
  } else if (windhover::tools::publish_file(partial, path, failure)) {
    failure.clear();
  }
  if (!failure.empty()) {
    std::fprintf(stderr, "windhover-qformat: cannot write %s\n", failure.c_str());
    return 2;
  }
  std::printf("windhover-qformat: updated %s\n", path.c_str());
  return windhover::tools::stdout_ok(kProgram) ? 0 : 2;
}
