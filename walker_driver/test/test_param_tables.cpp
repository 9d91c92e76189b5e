// The driver's and the emulator's parameter tables (src/ros/driver_params.h, emulator_params.h),
// without ROS: each entry has a range and a default inside it; config/driver.yaml and
// config/emulator.yaml name only the table's parameters, each with a value of its type, in range
// and equal to the table's default; README.md (the package's) holds each table as the table
// prints it. The nodes refusing a bad value of each entry: hil_bad_parameters.
#include <gtest/gtest.h>
#include <walker_ros_utils/param_table_checks.h>

#include "../src/ros/driver_params.h"
#include "../src/ros/emulator_params.h"

namespace {
using walker_ros_utils::checkDocumented;
using walker_ros_utils::checkParamTable;
using walker_ros_utils::checkYamlAgainstTable;
using walker_ros_utils::readText;

const std::string kPackage = WALKER_DRIVER_SOURCE_DIR;

TEST(ParamTables, EveryEntryHasARangeAndADefaultInsideIt) {
  EXPECT_EQ(checkParamTable(walker_driver::driverParams()), "");
  EXPECT_EQ(checkParamTable(walker_driver::emulatorParams()), "");
}

TEST(ParamTables, TheYamlFilesHoldTheTablesDefaults) {
  EXPECT_EQ(checkYamlAgainstTable(walker_driver::driverParams(), kPackage + "/config/driver.yaml"),
            "");
  // emulator.yaml sets two values of its own: ground_truth_rate (whose default is the node's
  // state_rate) at 200 Hz, and 5 mA of current noise (the node's default: none).
  EXPECT_EQ(
      checkYamlAgainstTable(walker_driver::emulatorParams(), kPackage + "/config/emulator.yaml",
                            {"ground_truth_rate", "current_noise"}),
      "");
}

TEST(ParamTables, TheReadmeDocumentsEveryParameter) {
  const std::string readme = readText(kPackage + "/README.md");
  ASSERT_FALSE(readme.empty());
  EXPECT_EQ(checkDocumented(walker_driver::driverParams(), readme, "walker_driver/README.md"), "");
  EXPECT_EQ(checkDocumented(walker_driver::emulatorParams(), readme, "walker_driver/README.md"),
            "");
}

}  // namespace
