// The emulator's parameter table (src/ros/emulator_params.h), without ROS: each entry has a range
// and a default inside it; config/emulator.yaml names only the table's parameters, each with a
// value of its type, in range and equal to the table's default (but its two values of its own);
// README.md (the package's) holds the table as the table prints it; every entry is bound to its
// field of EmulatorOptions (or is one the node reads itself). The node refusing a bad value
// of each entry: hil_bad_parameters. (The driver's table: walker_driver's test_param_tables.cpp.)
#include <gtest/gtest.h>
#include <walker_ros_utils/param_table_checks.h>

#include "../src/ros/emulator_params.h"

namespace {
using walker_ros_utils::checkDocumented;
using walker_ros_utils::checkParamTable;
using walker_ros_utils::checkYamlAgainstTable;
using walker_ros_utils::readText;

const std::string kPackage = WALKER_EMULATOR_SOURCE_DIR;

TEST(ParamTables, EveryEntryHasARangeAndADefaultInsideIt) {
  EXPECT_EQ(checkParamTable(walker_emulator::emulatorParams()), "");
}

TEST(ParamTables, TheYamlFilesHoldTheTablesDefaults) {
  // emulator.yaml sets two values of its own: ground_truth_rate (whose default is the node's
  // state_rate) at 200 Hz, and 5 mA of current noise (the node's default: none).
  EXPECT_EQ(
      checkYamlAgainstTable(walker_emulator::emulatorParams(), kPackage + "/config/emulator.yaml",
                            {"ground_truth_rate", "current_noise"}),
      "");
}

TEST(ParamTables, TheReadmeDocumentsEveryParameter) {
  const std::string readme = readText(kPackage + "/README.md");
  ASSERT_FALSE(readme.empty());
  EXPECT_EQ(checkDocumented(walker_emulator::emulatorParams(), readme, "walker_emulator/README.md"),
            "");
}

// So a row added without its field fails here (readTable would refuse to read it).
TEST(ParamTables, EveryEntryIsBoundToItsFieldOrReadByTheNodeItself) {
  EXPECT_EQ(walker_ros_utils::checkBindings<walker_emulator::EmulatorOptions>(
                walker_emulator::emulatorParams(), walker_emulator::emulatorSpecialParams()),
            "");
}

}  // namespace
