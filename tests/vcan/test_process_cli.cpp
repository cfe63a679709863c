// The two-process programs' command lines, on any host (no CAN interface needed): --help,
// flags refused with a message and a non-zero exit, and a clear error when there is no CAN.
#include <gtest/gtest.h>

#include <sys/socket.h>
#include <unistd.h>
#include <linux/can.h>

#include <string>

#include "child_process.hpp"
#include "vcan_test_util.hpp"

namespace windhover {
namespace {

using testing::bin;

using std::chrono::seconds;

struct Result {
  int rc;
  std::string out, err;
};

Result run(const std::vector<std::string>& argv) {
  const auto dir = testing::test_dir("cli");
  const int rc = testing::run(argv, dir / "out", dir / "err", seconds(30));
  return {rc, testing::slurp(dir / "out"), testing::slurp(dir / "err")};
}

bool host_has_af_can() {
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) return false;
  ::close(fd);
  return true;
}

TEST(ProcessCli, HelpDescribesTheFlags) {
  for (const char* prog : {"windhover-fc", "windhover-plant"}) {
    const Result r = run({bin(prog), "--help"});
    EXPECT_EQ(r.rc, 0) << prog;
    for (const char* flag : {"--iface", "--mode", "--log", "--json", "--trajectory", "--payload"}) {
      EXPECT_NE(r.out.find(flag), std::string::npos) << prog << " --help lacks " << flag;
    }
  }
  const Result b = run({bin("windhover-canbench"), "--help"});
  EXPECT_EQ(b.rc, 0);
  EXPECT_NE(b.out.find("--rounds"), std::string::npos);
}

TEST(ProcessCli, BadFlagsAreRefused) {
  for (const char* prog : {"windhover-fc", "windhover-plant"}) {
    const Result mode = run({bin(prog), "--mode", "sideways"});
    EXPECT_NE(mode.rc, 0) << prog;
    EXPECT_NE(mode.err.find("--mode"), std::string::npos) << mode.err;
    const Result unknown = run({bin(prog), "--no-such-flag"});
    EXPECT_NE(unknown.rc, 0) << prog;
    EXPECT_NE(unknown.err.find("no-such-flag"), std::string::npos) << unknown.err;
    const Result traj = run({bin(prog), "--trajectory", "spiral"});
    EXPECT_NE(traj.rc, 0) << prog;
  }
  const Result window = run({bin("windhover-plant"), "--window-us", "20000"});
  EXPECT_NE(window.rc, 0);
  const Result phase = run({bin("windhover-fc"), "--phase-us", "-5"});
  EXPECT_NE(phase.rc, 0);
}

TEST(ProcessCli, NoCanIsAClearErrorAndExitCode2) {
  const bool af_can = host_has_af_can();
  for (const char* prog : {"windhover-fc", "windhover-plant", "windhover-canbench"}) {
    const Result r = run({bin(prog), "--iface", "whnope0"});
    EXPECT_EQ(r.rc, 2) << prog << ": " << r.err;
    EXPECT_EQ(r.err.rfind(std::string(prog) + ": ", 0), 0u) << r.err;
    // Without AF_CAN in the kernel (this project's CI) the socket itself is refused; with it,
    // the interface is missing. Either way the message says what to do.
    const char* expected = af_can ? "'whnope0' does not exist" : "this kernel has no SocketCAN support";
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    if (!af_can) {
      EXPECT_NE(r.err.find("run-in-uml.sh"), std::string::npos) << r.err;
    }
  }
}

}  // namespace
}  // namespace windhover
