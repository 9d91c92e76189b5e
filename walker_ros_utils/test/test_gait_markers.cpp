// walker_ros_utils::GaitMarkers (gait_markers.h): the gait view's markers from points in their
// frame, as the simulator and the gait estimator give them.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "walker_ros_utils/gait_markers.h"

namespace {
using visualization_msgs::Marker;
using walker_ros_utils::FootprintLeg;
using walker_ros_utils::GaitMarkers;

geometry_msgs::Point point(double x, double y, double z) {
  geometry_msgs::Point p;
  p.x = x;
  p.y = y;
  p.z = z;
  return p;
}

const Marker& named(const visualization_msgs::MarkerArray& a, const std::string& ns) {
  for (const Marker& m : a.markers)
    if (m.ns == ns) return m;
  throw std::runtime_error("no marker " + ns);
}

TEST(GaitMarkers, FlatFloorUnderTheStanceFootFootprintsPathsAndText) {
  GaitMarkers markers("odom", 3, 2);
  ros::Time stamp(12.5);
  const auto& empty = markers.build(point(0.0, 0.0, 0.8), 0.0, stamp, "start");
  EXPECT_EQ(empty.markers.size(), 5u);
  for (const Marker& m : empty.markers) {
    EXPECT_EQ(m.header.frame_id, "odom");
    EXPECT_EQ(m.header.stamp, stamp);
  }
  EXPECT_EQ(named(empty, "footprints").action, Marker::DELETE);
  EXPECT_EQ(named(empty, "hip_path").action, Marker::DELETE);
  EXPECT_EQ(named(empty, "swing_tip_path").action, Marker::DELETE);

  markers.addFootprint(0.0, FootprintLeg::kInner);
  markers.addFootprint(0.3, FootprintLeg::kOuter);
  markers.addFootprint(0.6, FootprintLeg::kInner);  // only 2 kept: the first is dropped
  for (int i = 0; i < 4; ++i)                       // 3 path points kept
    markers.addSample(point(0.1 * i, 0.0, 0.8), point(0.1 * i, 0.0, 0.01), i < 2 ? 0 : 1);
  const auto& a = markers.build(point(0.35, 0.0, 0.8), 0.6, stamp, "step 2");
  const Marker& floor = named(a, "floor");
  EXPECT_NEAR(floor.pose.position.x, 0.6, 1e-12);
  EXPECT_NEAR(floor.pose.position.z, -0.5 * floor.scale.z, 1e-12);
  EXPECT_NEAR(floor.pose.orientation.w, 1.0, 1e-12);
  const Marker& feet = named(a, "footprints");
  EXPECT_EQ(feet.action, Marker::ADD);
  ASSERT_EQ(feet.points.size(), 3u);  // the outer legs' two, the inner's one
  EXPECT_NEAR(feet.points[0].x, 0.3, 1e-12);
  EXPECT_NEAR(feet.points[2].x, 0.6, 1e-12);
  EXPECT_EQ(named(a, "hip_path").points.size(), 3u);
  // Segments of the same step only: 0 -> 1 and 2 -> 3.
  EXPECT_EQ(named(a, "swing_tip_path").points.size(), 4u);
  const Marker& text = named(a, "text");
  EXPECT_EQ(text.text, "step 2");
  EXPECT_NEAR(text.pose.position.x, 0.35, 1e-12);
  EXPECT_NEAR(text.pose.position.z, 1.05, 1e-12);

  markers.clear();
  EXPECT_EQ(named(markers.build(point(0, 0, 0.8), 0.0, stamp, ""), "footprints").action,
            Marker::DELETE);
}

TEST(GaitMarkers, TheFloorDescendsAlongXOnASlope) {
  const double slope = 0.05;
  GaitMarkers markers("world", 10, 10, slope);
  const geometry_msgs::Point p = markers.floorPoint(2.0);
  EXPECT_NEAR(p.x, 2.0 * std::cos(slope), 1e-12);
  EXPECT_NEAR(p.z, -2.0 * std::sin(slope), 1e-12);
  const Marker& floor = named(markers.build(point(2, 0, 0.8), 2.0, ros::Time(1.0), ""), "floor");
  // The slab's top face through the floor point: its centre half its thickness below, along the
  // floor's normal.
  EXPECT_NEAR(floor.pose.position.x, p.x - 0.5 * floor.scale.z * std::sin(slope), 1e-12);
  EXPECT_NEAR(floor.pose.position.z, p.z - 0.5 * floor.scale.z * std::cos(slope), 1e-12);
  EXPECT_NEAR(floor.pose.orientation.y, std::sin(0.5 * slope), 1e-12);
}
}  // namespace
