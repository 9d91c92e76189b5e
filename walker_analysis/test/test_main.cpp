#include <gtest/gtest.h>

#include "walker_analysis/fit_command.h"

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  walker_sim::analysis::registerFitCommand();
  return RUN_ALL_TESTS();
}
