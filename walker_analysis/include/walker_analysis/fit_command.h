// walker_analysis's `fit` command, in its own library (walker_analysis_fitting: Ceres), so that the
// other commands start without it. A program that offers `fit` calls registerFitCommand() once
// before walkerAnalysisMain() or runCommand().
#pragma once

namespace walker_sim {
namespace analysis {
void registerFitCommand();
// `bag-steps` (the bag reader it needs is walker_analysis_bag's: set with setJointStateReader and
// setGaitEventReader), in the same library.
void registerBagStepsCommand();
}  // namespace analysis
}  // namespace walker_sim
