// The tests' way to run the walker_analysis tool in their own process, with the bag readers that
// the walker_analysis_fit executable installs: its exit code, stdout and stderr.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "walker_analysis/bag_walk.h"
#include "walker_analysis/commands.h"

namespace walker_sim {
namespace analysis {
namespace test {

struct MainRun {
  int exit_code = 0;
  std::string out, err;
};

inline MainRun runMain(std::vector<std::string> args) {
  setJointStateReader(readJointStatesBag);
  setGaitEventReader(readGaitEventsBag);
  args.insert(args.begin(), "walker_analysis");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  MainRun r;
  r.exit_code = walkerAnalysisMain(static_cast<int>(argv.size()), argv.data());
  r.out = testing::internal::GetCapturedStdout();
  r.err = testing::internal::GetCapturedStderr();
  return r;
}

}  // namespace test
}  // namespace analysis
}  // namespace walker_sim
