// walker_analysis: the gait-analysis tool (rosrun walker_sim walker_analysis --help).
#include "walker_sim/analysis/bag_walk.h"
#include "walker_sim/analysis/commands.h"

int main(int argc, char** argv) {
  walker_sim::analysis::setJointStateReader(walker_sim::analysis::readJointStatesBag);
  return walker_sim::analysis::walkerAnalysisMain(argc, argv);
}
