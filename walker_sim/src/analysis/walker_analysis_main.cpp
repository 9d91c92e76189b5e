// walker_analysis: the gait-analysis tool (rosrun walker_sim walker_analysis --help).
// `fit` (Ceres; rosbag for --bag) is walker_analysis_fit, beside this program: this one hands a
// fit over to it with execv, so the other commands map neither library at start-up.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <string>

#include <walker_ros_utils/own_executable.h>

#include "walker_sim/analysis/commands.h"

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "fit") == 0) {
    const std::string fit = walker_ros_utils::siblingExecutable("walker_analysis_fit");
    if (!fit.empty()) execv(fit.c_str(), argv);
    std::cerr << "walker_analysis fit: error: cannot run "
              << (fit.empty() ? "walker_analysis_fit" : fit) << ": " << std::strerror(errno)
              << "\n";
    return 1;
  }
  return walker_sim::analysis::walkerAnalysisMain(argc, argv);
}
