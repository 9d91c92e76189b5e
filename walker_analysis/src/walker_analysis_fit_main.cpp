// walker_analysis_fit: walker_analysis with `fit` (Ceres) and the bag reader of `fit --bag`
// (rosbag). walker_analysis runs it for `fit`; it serves every command.
#include "walker_analysis/bag_walk.h"
#include "walker_analysis/commands.h"
#include "walker_analysis/fit_command.h"

int main(int argc, char** argv) {
  walker_sim::analysis::registerFitCommand();
  walker_sim::analysis::setJointStateReader(walker_sim::analysis::readJointStatesBag);
  return walker_sim::analysis::walkerAnalysisMain(argc, argv);
}
