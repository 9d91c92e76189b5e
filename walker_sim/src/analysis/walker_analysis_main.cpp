// walker_analysis: the gait-analysis tool (rosrun walker_sim walker_analysis --help).
// `fit` (Ceres; rosbag for --bag) is walker_analysis_fit, beside this program: this one hands a
// fit over to it with execv, so the other commands map neither library at start-up.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "walker_sim/analysis/commands.h"

namespace {
std::string siblingProgram(const char* name) {
  std::vector<char> buf(4096);
  const ssize_t n = readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0) return {};
  std::string self(buf.data(), static_cast<std::size_t>(n));
  const std::size_t slash = self.rfind('/');
  return slash == std::string::npos ? std::string() : self.substr(0, slash + 1) + name;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "fit") == 0) {
    const std::string fit = siblingProgram("walker_analysis_fit");
    if (!fit.empty()) execv(fit.c_str(), argv);
    std::cerr << "walker_analysis fit: error: cannot run "
              << (fit.empty() ? "walker_analysis_fit" : fit) << ": " << std::strerror(errno)
              << "\n";
    return 1;
  }
  return walker_sim::analysis::walkerAnalysisMain(argc, argv);
}
