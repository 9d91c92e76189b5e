// walker_analysis_fit: walker_analysis with `fit` (Ceres), `bag-steps` and the bag reader of
// both (rosbag). walker_analysis runs it for `fit`; it serves every command.
#include "walker_analysis/bag_walk.h"
#include "walker_analysis/commands.h"
#include "walker_analysis/fit_command.h"

int main(int argc, char** argv) {
  walker_sim::analysis::registerFitCommand();
  walker_sim::analysis::registerBagStepsCommand();
  walker_sim::analysis::setJointStateReader(walker_sim::analysis::readJointStatesBag);
  walker_sim::analysis::setGaitEventReader(walker_sim::analysis::readGaitEventsBag);
  return walker_sim::analysis::walkerAnalysisMain(argc, argv);
}
