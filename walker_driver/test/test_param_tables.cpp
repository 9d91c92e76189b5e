// The driver's parameter table (src/ros/driver_params.h), without ROS: each entry has a range and
// a default inside it; config/driver.yaml names only the table's parameters, each with a value of
// its type, in range and equal to the table's default; README.md (the package's) holds the table
// as the table prints it. The node refusing a bad value of each entry: walker_emulator's
// hil_bad_parameters. (The emulator's table: walker_emulator's test_param_tables.cpp.)
#include <gtest/gtest.h>
#include <walker_ros_utils/param_table_checks.h>

#include "../src/ros/driver_params.h"

namespace {
using walker_ros_utils::checkDocumented;
using walker_ros_utils::checkParamTable;
using walker_ros_utils::checkYamlAgainstTable;
using walker_ros_utils::readText;

const std::string kPackage = WALKER_DRIVER_SOURCE_DIR;

TEST(ParamTables, EveryEntryHasARangeAndADefaultInsideIt) {
  EXPECT_EQ(checkParamTable(walker_driver::driverParams()), "");
}

TEST(ParamTables, TheYamlFilesHoldTheTablesDefaults) {
  EXPECT_EQ(checkYamlAgainstTable(walker_driver::driverParams(), kPackage + "/config/driver.yaml"),
            "");
}

TEST(ParamTables, TheReadmeDocumentsEveryParameter) {
  const std::string readme = readText(kPackage + "/README.md");
  ASSERT_FALSE(readme.empty());
  EXPECT_EQ(checkDocumented(walker_driver::driverParams(), readme, "walker_driver/README.md"), "");
}

// Every entry of the driver's table goes to its field of NodeOptions (walker_ros_utils::readTable),
// or is one the node reads itself (driverSpecialParams: a string or a list; a default from the
// URDF): a row added without its field fails here.
TEST(ParamTables, EveryDriverEntryIsBoundToItsFieldOrReadByTheNodeItself) {
  EXPECT_EQ(walker_ros_utils::checkBindings<walker_driver::NodeOptions>(
                walker_driver::driverParams(), walker_driver::driverSpecialParams()),
            "");
}

}  // namespace
