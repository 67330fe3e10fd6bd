// `--force` replaces a capture in one step: the writer killed at the moment of the swap (strace
// injects SIGKILL into the system call) leaves the old capture whole, and a file system that
// cannot exchange folders still gets the new one (the two-rename fallback).

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>

#include "CliRun.h"
#include "TestPaths.h"
#include "segue/capture/NativeFormat.h"

namespace segue {
namespace {

using test::shellQuoted;

class ReplaceCapture : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::system("strace -V >/dev/null 2>&1") != 0) GTEST_SKIP() << "strace not installed";
    ASSERT_EQ(synth("ready", ""), 0);
  }
  // `segue synth` of `motion` into the capture, with --force, under `strace` options (none: no
  // strace). Returns the exit status as the shell gives it (137: killed).
  int synth(const std::string& motion, const std::string& strace, bool force = false) const {
    std::string command = strace.empty() ? "" : "strace -f -o /dev/null " + strace + " ";
#ifdef __SANITIZE_ADDRESS__
    // LeakSanitizer cannot run under ptrace (it stops the process's threads the same way).
    if (!strace.empty()) command = "ASAN_OPTIONS=detect_leaks=0 " + command;
#endif
    command += shellQuoted(SEGUE_CLI_BINARY) + " synth --motion " + motion +
               " --duration 0.2 --width 64 --height 48 --out " + shellQuoted(capture_) +
               (force ? " --force" : "") + " >/dev/null 2>&1";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  std::string nameOnDisk() const {
    Result<Capture> read = readNativeCapture(capture_);
    return read ? read->name() : "unreadable: " + read.status().describe();
  }
  test::ScratchDir scratch_{"replace-capture"};
  std::filesystem::path capture_ = scratch_ / "C";
};

TEST_F(ReplaceCapture, AWriterKilledAtTheSwapLeavesTheOldCaptureWhole) {
  const int killed = synth("hurray", "-e inject=renameat2:signal=KILL:when=1", true);
  EXPECT_NE(killed, 0);
  EXPECT_EQ(nameOnDisk(), "ready");
  ASSERT_EQ(synth("hurray", "", true), 0);
  EXPECT_EQ(nameOnDisk(), "hurray");
}

TEST_F(ReplaceCapture, WithoutExchangeTheFallbackStillReplacesIt) {
  ASSERT_EQ(synth("hurray", "-e inject=renameat2:error=EINVAL", true), 0);
  EXPECT_EQ(nameOnDisk(), "hurray");
  for (const auto& entry : std::filesystem::directory_iterator(scratch_.path()))
    EXPECT_EQ(entry.path().filename().string()[0] == '.', false) << entry.path();
}

}  // namespace
}  // namespace segue
