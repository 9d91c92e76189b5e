// Total arithmetic on received ROS times. ros::Time - ros::Time builds a ros::Duration, which
// throws std::runtime_error when the difference leaves the signed 32-bit seconds range (a
// stamp of 4e9 s against now does it); a throw out of a callback ends the process. Every node
// of the suite computes with a received stamp only through these functions: 64-bit
// nanoseconds, defined for every sec/nsec a message can carry (nsec need not be < 1e9).
#pragma once

#include <ros/time.h>

#include <cmath>
#include <cstdint>
#include <iomanip>
#include <sstream>
#include <string>

namespace walker_ros_utils {

inline std::int64_t toNanoseconds(const ros::Time& t) {
  return static_cast<std::int64_t>(t.sec) * 1000000000LL + static_cast<std::int64_t>(t.nsec);
}

// a - b in seconds, for any two times (never throws).
inline double secondsBetween(const ros::Time& a, const ros::Time& b) {
  return 1e-9 * static_cast<double>(toNanoseconds(a) - toNanoseconds(b));
}

// How far a received stamp may lie from the receiver's clock.
struct StampWindow {
  double max_ahead_s = 1.0;  // stamp - now at most this (clock skew, a /clock not yet received)
  double max_age_s = 10.0;   // now - stamp at most this
};

enum class StampVerdict : std::uint8_t {
  kInWindow,
  kUnstamped,  // zero: the sender did not stamp it (accepted; no latency is computed)
  kMalformed,  // nsec >= 1e9
  kAhead,      // more than max_ahead_s after now
  kTooOld,     // more than max_age_s before now
  kNoClock,    // now is zero (sim time before the first /clock): the stamp cannot be judged
};

// A stamp of kInWindow, kUnstamped or kNoClock is usable; the others are rejected and counted.
inline bool stampAccepted(StampVerdict v) {
  return v == StampVerdict::kInWindow || v == StampVerdict::kUnstamped ||
         v == StampVerdict::kNoClock;
}

// Judges stamp against now; *age_s (if given) is now - stamp in seconds (0 unless in the window).
inline StampVerdict checkStamp(const ros::Time& stamp, const ros::Time& now,
                               const StampWindow& window, double* age_s = nullptr) {
  if (age_s) *age_s = 0.0;
  if (stamp.nsec >= 1000000000U) return StampVerdict::kMalformed;
  if (stamp.isZero()) return StampVerdict::kUnstamped;
  if (now.isZero()) return StampVerdict::kNoClock;
  const double age = secondsBetween(now, stamp);
  if (-age > window.max_ahead_s) return StampVerdict::kAhead;
  if (age > window.max_age_s) return StampVerdict::kTooOld;
  if (age_s) *age_s = age;
  return StampVerdict::kInWindow;
}

// The time a stamp from a source is judged against: the receiver's clock, or the last stamp
// accepted from that source when that is later. A clock another node can move (a foreign
// /clock going back, rosbag play --clock beside a lockstep run) then cannot make the source's
// own next stamps look ahead; a stamp far ahead of both is still refused.
inline ros::Time stampReference(const ros::Time& now, const ros::Time& last_accepted) {
  return toNanoseconds(last_accepted) > toNanoseconds(now) ? last_accepted : now;
}

// One line for a log: why the stamp was refused.
inline std::string describeStamp(const ros::Time& stamp, const ros::Time& now,
                                 const StampWindow& window, StampVerdict verdict) {
  std::ostringstream s;
  s.precision(12);
  s << "stamp " << stamp.sec << "." << std::setw(9) << std::setfill('0') << stamp.nsec
    << std::setfill(' ') << " s";
  switch (verdict) {
    case StampVerdict::kMalformed:
      s << " has nsec >= 1e9";
      break;
    case StampVerdict::kAhead:
      s << " lies " << -secondsBetween(now, stamp) << " s ahead of the clock (" << now.toSec()
        << " s; at most " << window.max_ahead_s << " s allowed)";
      break;
    case StampVerdict::kTooOld:
      s << " is " << secondsBetween(now, stamp) << " s old (clock " << now.toSec() << " s; at most "
        << window.max_age_s << " s allowed)";
      break;
    default:
      s << " is accepted";
  }
  return s.str();
}

}  // namespace walker_ros_utils
