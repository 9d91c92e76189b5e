// walker_sim::checkBagPath, the check of walker_record's ~bag (and of record.launch's bag:=,
// through walker_record --check-bag-hex): the bag's file exactly as named, or one reason.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>
#include <walker_ros_utils/temp_dir.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "walker_sim/ros/bag_path.h"

using walker_sim::BagPathCheck;
using walker_sim::checkBagPath;

namespace {
void expectPath(const BagPathCheck& c, const std::string& path) {
  EXPECT_EQ(c.error, "") << path;
  EXPECT_EQ(c.path, path);
}

void expectRefused(const BagPathCheck& c, const std::string& error) {
  EXPECT_EQ(c.error, error);
  EXPECT_EQ(c.path, "");
  EXPECT_EQ(c.error.find('\n'), std::string::npos);
}

size_t entriesIn(const std::string& dir) {
  size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.path().empty() ? 0 : 1;
  return n;
}
}  // namespace

TEST(BagPath, SpacesAndApostrophesAreKeptExactly) {
  walker_ros_utils::TempDir dir("walker_bag_path");
  expectPath(checkBagPath(dir.file("my run.bag"), "/nonexistent"), dir.file("my run.bag"));
  expectPath(checkBagPath(dir.file("it's"), "/nonexistent"), dir.file("it's.bag"));
  expectPath(checkBagPath(dir.file(" lead and trail .bag "), "/"),
             dir.file(" lead and trail .bag .bag"));
  std::filesystem::create_directory(dir.file("a b'c"));
  expectPath(checkBagPath("a b'c/x y", dir.path()), dir.file("a b'c/x y.bag"));
  expectPath(checkBagPath("", dir.path()), "");  // the recorder's own name, in base_dir
  EXPECT_EQ(entriesIn(dir.path()), 1u) << "the write probe was left behind";
}

TEST(BagPath, ControlCharactersAreRefused) {
  walker_ros_utils::TempDir dir("walker_bag_path");
  expectRefused(checkBagPath(dir.file("a\nb.bag"), "/"),
                "contains a control character (\\n): a bag's name must fit on one line");
  expectRefused(checkBagPath(dir.file("a\x1b[31m.bag"), "/"),
                "contains a control character (\\x1b): a bag's name must fit on one line");
  EXPECT_EQ(walker_sim::printablePath("a\tb\rc\x7f"), "a\\tb\\rc\\x7f");
}

TEST(BagPath, NamesThatAreNoFileAreRefused) {
  walker_ros_utils::TempDir dir("walker_bag_path");
  for (const std::string& name :
       {dir.path() + "/", dir.file("."), dir.file(".."), std::string("/")})
    expectRefused(checkBagPath(name, "/"), "names a directory, not a file (give DIR/NAME.bag)");
  std::filesystem::create_directory(dir.file("taken.bag"));
  expectRefused(checkBagPath(dir.file("taken"), "/"),
                dir.file("taken.bag") + " is a directory, not a bag file");
  ASSERT_EQ(mkfifo(dir.file("fifo.bag").c_str(), 0600), 0);
  expectRefused(checkBagPath(dir.file("fifo.bag"), "/"),
                dir.file("fifo.bag") + " is a FIFO, not a bag file");
  const std::string longest(255 - 4 - 7, 'x');  // NAME_MAX with ".bag" and ".active"
  expectPath(checkBagPath(dir.file(longest), "/"), dir.file(longest + ".bag"));
  expectRefused(checkBagPath(dir.file(longest + "y"), "/"),
                "the file name is 249 bytes long: at most 248 here (the recorder writes "
                "NAME.active first)");
}

TEST(BagPath, DirectoriesThatCannotTakeTheBagAreRefused) {
  walker_ros_utils::TempDir dir("walker_bag_path");
  expectRefused(checkBagPath(dir.file("no such/x.bag"), "/"),
                "no such directory " + dir.file("no such"));
  expectRefused(checkBagPath("missing/x.bag", dir.path()),
                "no such directory " + dir.file("missing"));
  std::ofstream(dir.file("file")) << "a file";
  expectRefused(checkBagPath(dir.file("file/x.bag"), "/"),
                dir.file("file") + " is not a directory");
  // /proc takes no new file, not even from root (whom file modes do not stop).
  expectRefused(checkBagPath("/proc/walker.bag", "/"),
                "cannot write into /proc: " + std::string(std::strerror(ENOENT)));
  if (geteuid() != 0) {
    std::filesystem::create_directory(dir.file("read_only"));
    chmod(dir.file("read_only").c_str(), 0500);
    expectRefused(checkBagPath(dir.file("read_only/x.bag"), "/"),
                  "cannot write into " + dir.file("read_only") + ": " + std::strerror(EACCES));
  }
}

// A BAG.active is a recording that did not end (a crash, a kill -9): it is not overwritten.
TEST(BagPath, AnUnfinishedRecordingIsNotOverwritten) {
  walker_ros_utils::TempDir dir("walker_bag_path");
  std::ofstream(dir.file("run.bag.active")) << "half a recording";
  expectRefused(checkBagPath(dir.file("run.bag"), "/"),
                dir.file("run.bag.active") +
                    " exists (a recording that did not end: `rosbag reindex` it, or remove it)");
  std::ofstream(dir.file("old.bag")) << "an old bag";  // a finished one is replaced, as rosbag does
  expectPath(checkBagPath(dir.file("old.bag"), "/"), dir.file("old.bag"));
}
