// core::WriteFileAtomic when the disk is full: the old file stays whole, no temporary file is
// left behind (a full disk filled further by failed snapshot attempts), and the error names
// the file and the reason. A full disk is made with RLIMIT_FSIZE (writes past it fail with
// EFBIG, like ENOSPC part-way through a file), in a child process so the limit stays there.
#include "coco/core/util.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace coco::core {
namespace {

std::string TempDir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "/" + name + "_" + std::to_string(::getpid());
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

TEST(WriteFileAtomic, AFailedWriteLeavesTheOldFileAndNoTemporaryFile) {
  const std::string dir = TempDir("wfa_full");
  const std::string path = dir + "/state.bin";
  WriteFileAtomic(path, std::string(1000, 'a'));
  const pid_t child = ::fork();
  if (child == 0) {
    ::signal(SIGXFSZ, SIG_IGN);  // a write past the limit fails with EFBIG instead
    rlimit lim{4096, RLIM_INFINITY};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    int code = 0;
    try {
      WriteFileAtomic(path, std::string(100000, 'b'));
      code = 10;  // must have failed
    } catch (const std::exception& e) {
      const std::string what = e.what();
      if (what.find(path) == std::string::npos) code = 11;
      if (what.find("File too large") == std::string::npos) code = 12;
    }
    std::_Exit(code);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "10: no error, 11: no file name, 12: no reason";
  std::string back;
  ASSERT_TRUE(ReadFile(path, &back));
  EXPECT_EQ(back, std::string(1000, 'a'));  // the old contents, whole
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(e.path().filename(), "state.bin") << "left behind: " << e.path();
  }
  EXPECT_EQ(files, 1);
  std::filesystem::remove_all(dir);
}

TEST(WriteFileAtomic, AnUncreatableFileNamesItAndTheReason) {
  try {
    WriteFileAtomic("/proc/no/such/dir/state.bin", "x");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/no/such/dir/state.bin"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace coco::core
