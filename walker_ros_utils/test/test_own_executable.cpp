// own_executable.h: the running program's path and directory are the kernel's (/proc/self/exe),
// not argv[0] or the working directory: a copy of this test in a directory of its own, started
// from another directory and through a symbolic link elsewhere, names the copy's directory.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include "walker_ros_utils/own_executable.h"
#include "walker_ros_utils/temp_dir.h"

namespace {
namespace fs = std::filesystem;
constexpr const char* kPrintDirectory = "--print-own-directory";

// What `command` (a shell command line) prints on stdout; its exit status in *status.
std::string output(const std::string& command, int* status) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof(buffer), pipe)) out.append(buffer, n);
  const int s = pclose(pipe);
  *status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  return out;
}

TEST(OwnExecutable, IsThisTestProgram) {
  const std::string self = walker_ros_utils::ownExecutablePath();
  ASSERT_FALSE(self.empty());
  EXPECT_EQ(self, fs::canonical(WALKER_OWN_EXECUTABLE_TEST).string());
  const std::string dir = fs::canonical(WALKER_OWN_EXECUTABLE_TEST).parent_path().string() + "/";
  EXPECT_EQ(walker_ros_utils::ownExecutableDirectory(), dir);
  EXPECT_EQ(walker_ros_utils::siblingExecutable("walker_analysis_fit"),
            dir + "walker_analysis_fit");
}

TEST(OwnExecutable, ACopyNamesItsOwnDirectoryWhereverItIsStartedFrom) {
  walker_ros_utils::TempDir copy_dir("walker_own_executable");
  walker_ros_utils::TempDir link_dir("walker_own_executable_link");
  const std::string copy = copy_dir.file("copy of the test");
  fs::copy_file(walker_ros_utils::ownExecutablePath(), copy);
  fs::permissions(copy, fs::perms::owner_all);
  const std::string link = link_dir.file("link");
  fs::create_symlink(copy, link);
  const std::string expected = fs::canonical(copy_dir.path()).string() + "/";
  for (const std::string& started_as : {"'" + copy + "'", std::string("./link")}) {
    int status = -1;
    const std::string out =
        output("cd '" + link_dir.path() + "' && " + started_as + " " + kPrintDirectory, &status);
    EXPECT_EQ(status, 0) << started_as;
    EXPECT_EQ(out, expected) << started_as;
  }
}
}  // namespace

int main(int argc, char** argv) {
  // The copy's part of the test above: print where it is, and nothing else.
  if (argc == 2 && std::string(argv[1]) == kPrintDirectory) {
    std::cout << walker_ros_utils::ownExecutableDirectory();
    return 0;
  }
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
