// The driver node runs on the robot's PC and links no simulator: neither a walker_sim library (the
// core, the closed loop, its messages), nor the emulator's, nor the analysis', nor Ceres (and what
// it brings: glog, SuiteSparse, BLAS). ldd lists every shared library the loader maps at start-up,
// the indirect ones too. (tools/check-ros-free-links.py checks the same in make test's
// ros_free_links, and walker_sim's simulation nodelet for Ceres.)
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace {

// The library names (the part before " => ") ldd lists for `exe`; *status: ldd's exit status.
std::vector<std::string> sharedLibraries(const std::string& exe, int* status) {
  FILE* pipe = popen(("ldd '" + exe + "' 2>&1").c_str(), "r");
  if (pipe == nullptr) {
    *status = -1;
    return {};
  }
  std::string text;
  char buffer[4096];
  while (const size_t n = fread(buffer, 1, sizeof(buffer), pipe)) text.append(buffer, n);
  *status = WEXITSTATUS(pclose(pipe));
  std::vector<std::string> names;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    const size_t begin = line.find_first_not_of(" \t");
    if (begin == std::string::npos) continue;
    names.push_back(line.substr(begin, line.find_first_of(" \t", begin) - begin));
  }
  return names;
}

TEST(DriverNode, LinksNoSimulatorAndNoCeres) {
  int status = 0;
  const std::vector<std::string> libraries = sharedLibraries(WALKER_DRIVER_NODE_EXE, &status);
  ASSERT_EQ(status, 0) << "ldd " << WALKER_DRIVER_NODE_EXE;
  std::string listed;
  bool core = false;
  for (const std::string& name : libraries) {
    listed += "  " + name + "\n";
    core = core || name.rfind("libwalker_driver_core", 0) == 0;
  }
  ASSERT_TRUE(core) << "ldd did not list libwalker_driver_core:\n" << listed;
  RecordProperty("shared_libraries", static_cast<int>(libraries.size()));
  std::printf("walker_driver_node: %zu shared libraries (ldd)\n", libraries.size());
  for (const std::string& name : libraries) {
    for (const char* forbidden :
         {"libwalker_sim", "libwalker_emulator", "libwalker_analysis", "libceres", "libglog",
          "libcholmod", "libsuitesparse", "libblas", "libcblas"}) {
      EXPECT_NE(name.rfind(forbidden, 0), 0u) << name << " (" << forbidden << ") in:\n" << listed;
    }
  }
}

}  // namespace
