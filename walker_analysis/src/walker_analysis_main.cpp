// walker_analysis: the gait-analysis tool (rosrun walker_analysis walker_analysis --help).
// `fit` (Ceres; rosbag for --bag) and `bag-steps` (rosbag) are walker_analysis_fit, beside this
// program: this one hands them over to it with execv, so the other commands map neither library
// at start-up.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

#include <walker_ros_utils/own_executable.h>

#include "walker_analysis/commands.h"

namespace {
constexpr const char* kFitProgram = "walker_analysis_fit";

// Why `fit` cannot run, when walker_analysis_fit could not be started.
std::string& fitUnavailableReason() {
  static std::string reason;
  return reason;
}

// `fit`'s options in this program when its sibling is missing: the command fails as any other
// does (walkerAnalysisMain: one line on stderr, with --json one JSON object on stdout, exit 1).
void fitUnavailable(walker_sim::analysis::OptionParser&) {
  throw std::runtime_error(fitUnavailableReason());
}
}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && (std::strcmp(argv[1], "fit") == 0 || std::strcmp(argv[1], "bag-steps") == 0)) {
    const std::string fit = walker_ros_utils::siblingExecutable(kFitProgram);
    if (!fit.empty()) execv(fit.c_str(), argv);
    const int error = errno;
    fitUnavailableReason() =
        (fit.empty() ? std::string("cannot find ") + kFitProgram +
                           " (the directory of this program is unknown: /proc/self/exe "
                           "cannot be read)"
                     : "cannot run " + fit + " (" + std::strerror(error) + ")") +
        ": walker_analysis " + argv[1] +
        " runs that program, which belongs beside walker_analysis: rebuild "
        "or reinstall walker_analysis";
    walker_sim::analysis::CommandHandlers unavailable;
    unavailable.options = fitUnavailable;
    walker_sim::analysis::setFitCommand(unavailable);
    walker_sim::analysis::setBagStepsCommand(unavailable);
  }
  return walker_sim::analysis::walkerAnalysisMain(argc, argv);
}
