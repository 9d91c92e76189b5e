// rostest node: walker_gait_estimator's parameter table (gaitEstimatorParams(),
// gait_estimator_params.h). Each entry has a range and a default inside it;
// config/gait_estimator.yaml names only the table's parameters, each equal to the table's default;
// walker_control/README.md holds the table as it prints it; every entry is bound to its field of
// GaitEstimatorNodeOptions (or is one the nodelet reads itself); and walker_gait_estimator, started
// with a bad value for every entry at once (among them ~max_stamp_ahead), exits with 1 and names
// each with its full name and its range.
#include <gtest/gtest.h>
#include <walker_ros_utils/param_table_checks.h>

#include "walker_control/ros/gait_estimator_params.h"

namespace {
using walker_control::gaitEstimatorParams;
const std::string kPackage = WALKER_CONTROL_SOURCE_DIR;

TEST(GaitEstimatorParams, EveryEntryHasARangeAndADefaultInsideIt) {
  EXPECT_EQ(walker_ros_utils::checkParamTable(gaitEstimatorParams()), "");
}

TEST(GaitEstimatorParams, TheYamlFileHoldsTheTablesDefaults) {
  const std::string yaml = kPackage + "/config/gait_estimator.yaml";
  EXPECT_EQ(walker_ros_utils::checkYamlAgainstTable(gaitEstimatorParams(), yaml), "");
}

TEST(GaitEstimatorParams, TheReadmeDocumentsEveryParameter) {
  const std::string readme = walker_ros_utils::readText(kPackage + "/README.md");
  ASSERT_FALSE(readme.empty());
  EXPECT_EQ(
      walker_ros_utils::checkDocumented(gaitEstimatorParams(), readme, "walker_control/README.md"),
      "");
}

// So a row added without its field fails here (readTable would refuse to read it).
TEST(GaitEstimatorParams, EveryEntryIsBoundToItsFieldOrReadByTheNodeItself) {
  EXPECT_EQ(walker_ros_utils::checkBindings<walker_control::GaitEstimatorNodeOptions>(
                gaitEstimatorParams(), walker_control::gaitEstimatorSpecialParams()),
            "");
}

TEST(GaitEstimatorParams, EveryEntryIsRefusedOutOfItsRange) {
  bool max_stamp_ahead_tried = false;
  for (const auto& b : walker_ros_utils::badValues(gaitEstimatorParams(), "/table_gait_estimator"))
    max_stamp_ahead_tried |= b.arg.rfind("_max_stamp_ahead:=", 0) == 0;
  EXPECT_TRUE(max_stamp_ahead_tried);
  EXPECT_EQ(walker_ros_utils::whyBadValuesNotRefused(
                "walker_gait_estimator", "/table_gait_estimator", gaitEstimatorParams()),
            "");
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
