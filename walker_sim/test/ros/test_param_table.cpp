// rostest node: walker_sim_node's parameter table (simParams(), sim_options.h). Each entry has a
// range and a default inside it; config/sim.yaml names only the table's parameters, each with a
// value of its type, in range and equal to the table's default; walker_sim/README.md holds the
// table as it prints it; every entry is bound to its field of SimNodeOptions (or is one the node
// reads itself); and walker_sim_node, started with a bad value for every entry at once,
// exits with 1 and names each with its full name and its range.
#include <gtest/gtest.h>
#include <walker_ros_utils/param_table_checks.h>

#include "walker_sim/ros/sim_options.h"

namespace {
const std::string kPackage = WALKER_SIM_SOURCE_DIR;

TEST(SimParams, EveryEntryHasARangeAndADefaultInsideIt) {
  EXPECT_EQ(walker_ros_utils::checkParamTable(walker_sim::simParams()), "");
}

TEST(SimParams, TheYamlFileHoldsTheTablesDefaults) {
  EXPECT_EQ(walker_ros_utils::checkYamlAgainstTable(walker_sim::simParams(),
                                                    kPackage + "/config/sim.yaml"),
            "");
}

TEST(SimParams, TheReadmeDocumentsEveryParameter) {
  const std::string readme = walker_ros_utils::readText(kPackage + "/README.md");
  ASSERT_FALSE(readme.empty());
  EXPECT_EQ(
      walker_ros_utils::checkDocumented(walker_sim::simParams(), readme, "walker_sim/README.md"),
      "");
}

// So a row added without its field fails here (readTable would refuse to read it).
TEST(SimParams, EveryEntryIsBoundToItsFieldOrReadByTheNodeItself) {
  EXPECT_EQ(walker_ros_utils::checkBindings<walker_sim::SimNodeOptions>(
                walker_sim::simParams(), walker_sim::simSpecialParams()),
            "");
}

TEST(SimParams, EveryEntryIsRefusedOutOfItsRange) {
  EXPECT_EQ(walker_ros_utils::whyBadValuesNotRefused("walker_sim_node", "/table_sim",
                                                     walker_sim::simParams()),
            "");
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
