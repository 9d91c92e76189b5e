// findPackageFile: a package's files at run time in a source, devel or install space, with no
// compiled-in path (the install space names no source or build directory).
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "walker_sim/package_files.h"

namespace fs = std::filesystem;

namespace {
// A package name no real tree has: the running test's own prefix is searched too.
constexpr char kPackage[] = "walker_package_files_test_pkg";

class PackageFiles : public testing::Test {
 protected:
  void SetUp() override {
    char templ[] = "/tmp/walker_package_files.XXXXXX";
    ASSERT_NE(::mkdtemp(templ), nullptr);
    root_ = templ;
    for (const char* name : {"ROS_PACKAGE_PATH", "CMAKE_PREFIX_PATH"}) {
      const char* value = std::getenv(name);
      saved_.push_back({name, value ? value : "", value != nullptr});
      ::unsetenv(name);
    }
  }
  void TearDown() override {
    for (const Saved& s : saved_) {
      if (s.set)
        ::setenv(s.name.c_str(), s.value.c_str(), 1);
      else
        ::unsetenv(s.name.c_str());
    }
    fs::remove_all(root_);
  }
  // Creates root_/relative (and its directories) holding `text`; returns its path.
  std::string write(const std::string& relative, const std::string& text = "x") {
    const fs::path path = root_ / relative;
    fs::create_directories(path.parent_path());
    std::ofstream(path) << text;
    return path.string();
  }
  std::string dir(const std::string& relative) const { return (root_ / relative).string(); }

  struct Saved {
    std::string name, value;
    bool set;
  };
  fs::path root_;
  std::vector<Saved> saved_;
};

TEST_F(PackageFiles, InstallSpaceShareOfCmakePrefixPath) {
  const std::string urdf = write(std::string("install/share/") + kPackage + "/urdf/a.urdf");
  ::setenv("CMAKE_PREFIX_PATH", ("/nonexistent:" + dir("install")).c_str(), 1);
  EXPECT_EQ(walker_sim::findPackageFile(kPackage, "urdf/a.urdf"), urdf);
}

TEST_F(PackageFiles, RosPackagePathComesFirst) {
  write(std::string("install/share/") + kPackage + "/urdf/a.urdf");
  const std::string source = write(std::string("src/") + kPackage + "/urdf/a.urdf");
  ::setenv("CMAKE_PREFIX_PATH", dir("install").c_str(), 1);
  ::setenv("ROS_PACKAGE_PATH", dir("src").c_str(), 1);
  EXPECT_EQ(walker_sim::findPackageFile(kPackage, "urdf/a.urdf"), source);
}

// A devel space's share/<pkg> has no urdf/: its .catkin names the source space, crawled as
// rospack does (a package.xml makes a package; CATKIN_IGNORE hides the build directory).
TEST_F(PackageFiles, DevelSpaceFindsItsSourceSpace) {
  write("ws/build/CATKIN_IGNORE");
  write(std::string("ws/build/") + kPackage + "/package.xml");
  write(std::string("ws/build/") + kPackage + "/urdf/a.urdf");
  write(std::string("ws/repo/") + kPackage + "/package.xml");
  const std::string source = write(std::string("ws/repo/") + kPackage + "/urdf/a.urdf");
  write(std::string("ws/build/devel/share/") + kPackage + "/cmake/x.cmake");
  write("ws/build/devel/.catkin", dir("ws"));
  ::setenv("CMAKE_PREFIX_PATH", dir("ws/build/devel").c_str(), 1);
  EXPECT_EQ(walker_sim::findPackageFile(kPackage, "urdf/a.urdf"), source);
}

TEST_F(PackageFiles, MissingNamesWhereItLooked) {
  ::setenv("CMAKE_PREFIX_PATH", dir("install").c_str(), 1);
  ::setenv("ROS_PACKAGE_PATH", dir("src").c_str(), 1);
  std::vector<std::string> searched;
  EXPECT_EQ(walker_sim::findPackageFile(kPackage, "urdf/a.urdf", &searched), "");
  const std::vector<std::string> first = {dir("src") + "/" + kPackage,
                                          dir("install") + "/share/" + kPackage};
  ASSERT_GE(searched.size(), first.size());
  EXPECT_EQ(std::vector<std::string>(searched.begin(), searched.begin() + 2), first);
}

// A directory where the file should be is not the file.
TEST_F(PackageFiles, OnlyRegularFiles) {
  fs::create_directories(dir(std::string("src/") + kPackage + "/urdf/a.urdf"));
  ::setenv("ROS_PACKAGE_PATH", dir("src").c_str(), 1);
  EXPECT_EQ(walker_sim::findPackageFile(kPackage, "urdf/a.urdf"), "");
}
}  // namespace
