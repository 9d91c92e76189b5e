#include <gtest/gtest.h>

#include "walker_analysis/fit_command.h"

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  walker_sim::analysis::registerFitCommand();
  walker_sim::analysis::registerBagStepsCommand();
  return RUN_ALL_TESTS();
}
