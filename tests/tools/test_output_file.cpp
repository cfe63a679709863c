// Output files appear only when complete (tools/lib/io/output_file.hpp): the CSV log, the trace and
// the weights file are written under a temporary name and renamed by a successful close.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/tools/temp_path.hpp"
#include "tools/lib/io/csv_log.hpp"
#include "tools/lib/io/output_file.hpp"
#include "tools/lib/io/trace_writer.hpp"
#include "tools/lib/io/weights_file.hpp"

namespace wt = windhover::tools;
namespace fs = std::filesystem;
using wt::test::temp_path;

namespace {

/// The files in dir whose names start with stem (the file and any temporary of it).
std::size_t files_like(const fs::path& file) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(file.parent_path())) {
    if (e.path().filename().string().rfind(file.filename().string(), 0) == 0) ++n;
  }
  return n;
}

}  // namespace

TEST(OutputFile, CsvLogAppearsOnlyOnClose) {
  const fs::path path = temp_path("out.csv");
  fs::remove(path);
  {
    wt::CsvLog log(path.string());
    ASSERT_TRUE(log.ok());
    EXPECT_FALSE(fs::exists(path));  // still under its temporary name
    EXPECT_EQ(files_like(path), 1u);
    ASSERT_TRUE(log.close());
  }
  ASSERT_TRUE(fs::exists(path));
  EXPECT_EQ(files_like(path), 1u);
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, wt::CsvLog::header());
  fs::remove(path);
}

TEST(OutputFile, UnclosedCsvLogLeavesNothing) {
  const fs::path path = temp_path("abandoned.csv");
  fs::remove(path);
  { wt::CsvLog log(path.string()); }
  EXPECT_EQ(files_like(path), 0u);
}

TEST(OutputFile, MissingDirectoryIsNamed) {
  const std::string path = temp_path("no-such-dir").string() + "/f.csv";
  wt::CsvLog log(path);
  EXPECT_FALSE(log.ok());
  EXPECT_NE(log.error().find(path), std::string::npos);
  EXPECT_NE(log.error().find("No such file or directory"), std::string::npos);
  std::string error;
  EXPECT_FALSE(wt::can_create_file(path, error));
  EXPECT_NE(error.find(path), std::string::npos);
  EXPECT_FALSE(wt::can_create_file(fs::temp_directory_path().string(), error));
  EXPECT_NE(error.find("is a directory"), std::string::npos);
}

TEST(OutputFile, TraceKeepsAnOldFileUntilTheNewOneIsComplete) {
  const fs::path path = temp_path("trace.log");
  { std::ofstream(path) << "old\n"; }
  {
    wt::TraceWriter w(path.string(), "vcan0");
    ASSERT_TRUE(w.ok());
    ASSERT_TRUE(w.comment("new"));
    // Abandoned (a failed run): the old file stays as it was.
  }
  {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "old");
  }
  EXPECT_EQ(files_like(path), 1u);
  {
    wt::TraceWriter w(path.string(), "vcan0");
    ASSERT_TRUE(w.comment("new"));
    ASSERT_TRUE(w.close());
  }
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "# new");
  EXPECT_EQ(files_like(path), 1u);
  fs::remove(path);
}

TEST(OutputFile, FullDeviceIsAWriteErrorNamingTheFile) {
  if (!fs::exists("/dev/full")) GTEST_FAIL() << "/dev/full is missing";
  wt::CsvLog log("/dev/full");
  ASSERT_TRUE(log.ok());  // written directly: a device gets no temporary beside it
  EXPECT_FALSE(log.close());
  EXPECT_NE(log.error().find("/dev/full"), std::string::npos);
  EXPECT_NE(log.error().find("No space left on device"), std::string::npos);
}

TEST(OutputFile, WeightsFileInAMissingDirectoryLeavesNothing) {
  const fs::path dir = temp_path("weights-dir");
  fs::create_directories(dir);
  wt::EstimatorWeights w;
  std::string error;
  EXPECT_FALSE(wt::write_weights_file((dir / "missing" / "w.json").string(), w, error));
  EXPECT_NE(error.find("missing/w.json"), std::string::npos);
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}
