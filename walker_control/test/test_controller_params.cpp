// rostest node: walker_control's parameter table (controllerParams(), controller_params.h). Each
// entry has a range and a default inside it; config/controller.yaml names only the table's
// parameters, each equal to the table's default; walker_control/README.md holds the table as it
// prints it; every entry is bound to its field of ControllerNodeOptions (or is one the nodelet
// reads itself); and walker_control_node, started with a bad value for every entry at once (among
// them ~max_stamp_ahead), exits with 1 and names each with its full name and its range.
#include <gtest/gtest.h>
#include <walker_ros_utils/param_table_checks.h>

#include "walker_control/ros/controller_params.h"

namespace {
using walker_control::controllerParams;
const std::string kPackage = WALKER_CONTROL_SOURCE_DIR;

TEST(ControllerParams, EveryEntryHasARangeAndADefaultInsideIt) {
  EXPECT_EQ(walker_ros_utils::checkParamTable(controllerParams()), "");
}

TEST(ControllerParams, TheYamlFileHoldsTheTablesDefaults) {
  const std::string yaml = kPackage + "/config/controller.yaml";
  EXPECT_EQ(walker_ros_utils::checkYamlAgainstTable(controllerParams(), yaml), "");
}

TEST(ControllerParams, TheReadmeDocumentsEveryParameter) {
  const std::string readme = walker_ros_utils::readText(kPackage + "/README.md");
  ASSERT_FALSE(readme.empty());
  EXPECT_EQ(
      walker_ros_utils::checkDocumented(controllerParams(), readme, "walker_control/README.md"),
      "");
}

// So a row added without its field fails here (readTable would refuse to read it).
TEST(ControllerParams, EveryEntryIsBoundToItsFieldOrReadByTheNodeItself) {
  EXPECT_EQ(walker_ros_utils::checkBindings<walker_control::ControllerNodeOptions>(
                controllerParams(), walker_control::controllerSpecialParams()),
            "");
}

TEST(ControllerParams, EveryEntryIsRefusedOutOfItsRange) {
  bool max_stamp_ahead_tried = false;
  for (const auto& b : walker_ros_utils::badValues(controllerParams(), "/table_controller"))
    max_stamp_ahead_tried |= b.arg.rfind("_max_stamp_ahead:=", 0) == 0;
  EXPECT_TRUE(max_stamp_ahead_tried);
  EXPECT_EQ(walker_ros_utils::whyBadValuesNotRefused("walker_control_node", "/table_controller",
                                                     controllerParams()),
            "");
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
