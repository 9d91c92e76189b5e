// Received times in total arithmetic (stamp_checks.h) and the one command source
// (command_source.h): no stamp a message can carry throws, and out-of-window stamps are
// refused the way the nodes count them.
#include <gtest/gtest.h>

#include <limits>

#include "walker_ros_utils/command_source.h"
#include "walker_ros_utils/stamp_checks.h"

using walker_ros_utils::checkStamp;
using walker_ros_utils::CommandSourceGate;
using walker_ros_utils::secondsBetween;
using walker_ros_utils::StampVerdict;
using walker_ros_utils::StampWindow;

namespace {
ros::Time raw(std::uint32_t sec, std::uint32_t nsec) {
  ros::Time t;  // as deserialized: not normalized
  t.sec = sec;
  t.nsec = nsec;
  return t;
}
}  // namespace

TEST(StampChecks, RosDurationThrowsWhereSecondsBetweenDoesNot) {
  const ros::Time now(1.7e9);
  const ros::Time hostile = raw(4000000000U, 0);
  EXPECT_THROW((void)(hostile - now + ros::Duration(1e9)), std::runtime_error);
  EXPECT_NO_THROW((void)(now - raw(0, 1)));
  EXPECT_DOUBLE_EQ(secondsBetween(hostile, now), 4.0e9 - 1.7e9);
  EXPECT_DOUBLE_EQ(secondsBetween(raw(0, 0), raw(std::numeric_limits<std::uint32_t>::max(), 0)),
                   -static_cast<double>(std::numeric_limits<std::uint32_t>::max()));
}

TEST(StampChecks, EveryExtremeStampIsJudgedWithoutThrowing) {
  const std::uint32_t max = std::numeric_limits<std::uint32_t>::max();
  const ros::Time now(1.7e9);
  for (std::uint32_t sec : {0U, 1U, 1700000000U, 2147483647U, 2147483648U, 4000000000U, max})
    for (std::uint32_t nsec : {0U, 1U, 999999999U, 1000000000U, max}) {
      double age = -1.0;
      EXPECT_NO_THROW(checkStamp(raw(sec, nsec), now, StampWindow(), &age));
    }
}

TEST(StampChecks, FarFutureStampIsAhead) {
  const ros::Time now(1.7e9);
  EXPECT_EQ(checkStamp(raw(4000000000U, 0), now, StampWindow()), StampVerdict::kAhead);
  EXPECT_FALSE(walker_ros_utils::stampAccepted(StampVerdict::kAhead));
}

TEST(StampChecks, WindowEdges) {
  const ros::Time now(100.0);
  StampWindow w;
  w.max_ahead_s = 1.0;
  w.max_age_s = 10.0;
  double age = 0.0;
  EXPECT_EQ(checkStamp(ros::Time(100.5), now, w, &age), StampVerdict::kInWindow);
  EXPECT_DOUBLE_EQ(age, -0.5);
  EXPECT_EQ(checkStamp(ros::Time(101.5), now, w), StampVerdict::kAhead);
  EXPECT_EQ(checkStamp(ros::Time(95.0), now, w, &age), StampVerdict::kInWindow);
  EXPECT_DOUBLE_EQ(age, 5.0);
  EXPECT_EQ(checkStamp(ros::Time(89.0), now, w), StampVerdict::kTooOld);
}

TEST(StampChecks, ZeroMalformedAndNoClock) {
  const ros::Time now(100.0);
  EXPECT_EQ(checkStamp(ros::Time(), now, StampWindow()), StampVerdict::kUnstamped);
  EXPECT_EQ(checkStamp(raw(100, 1000000000U), now, StampWindow()), StampVerdict::kMalformed);
  EXPECT_EQ(checkStamp(ros::Time(5.0), ros::Time(), StampWindow()), StampVerdict::kNoClock);
  EXPECT_TRUE(walker_ros_utils::stampAccepted(StampVerdict::kUnstamped));
  EXPECT_TRUE(walker_ros_utils::stampAccepted(StampVerdict::kNoClock));
  EXPECT_FALSE(walker_ros_utils::stampAccepted(StampVerdict::kMalformed));
}

TEST(CommandSourceGate, ObeysOnlyTheAllowedCallerIds) {
  CommandSourceGate gate({"/walker_control"});
  EXPECT_TRUE(gate.accept("/walker_control"));
  EXPECT_FALSE(gate.accept("/rostopic_123"));
  EXPECT_FALSE(gate.accept("/walker_control_2"));
  EXPECT_EQ(gate.rejected(), 2U);
  EXPECT_EQ(gate.lastForeignSource(), "/walker_control_2");
}

TEST(CommandSourceGate, EmptyListObeysEveryone) {
  CommandSourceGate gate;
  EXPECT_TRUE(gate.accept("/anyone"));
  EXPECT_EQ(gate.rejected(), 0U);
  EXPECT_EQ(gate.allowedText(), "any publisher");
}

// A /clock moved back by another node (1 s while the source is at 17 s) does not make the
// source's next stamp look ahead: it is judged against the source's own last stamp.
TEST(StampChecks, TheSourcesOwnTimeIsTheReferenceWhenTheClockLagsIt) {
  StampWindow window;
  window.max_ahead_s = 10.0;
  window.max_age_s = std::numeric_limits<double>::infinity();
  const ros::Time moved_clock(1.0), last(17.0), next(17.001);
  EXPECT_EQ(walker_ros_utils::checkStamp(next, moved_clock, window), StampVerdict::kAhead);
  EXPECT_EQ(walker_ros_utils::checkStamp(next, walker_ros_utils::stampReference(moved_clock, last),
                                         window),
            StampVerdict::kInWindow);
  // A clock ahead of the source stays the reference; a hostile stamp is still far ahead of both.
  EXPECT_EQ(walker_ros_utils::stampReference(ros::Time(20.0), last), ros::Time(20.0));
  EXPECT_EQ(walker_ros_utils::checkStamp(
                ros::Time(4e9), walker_ros_utils::stampReference(moved_clock, last), window),
            StampVerdict::kAhead);
}
