#include "walker_analysis/bag_walk.h"

#include <ros/exception.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/JointState.h>
#include <walker_control/joint_names.h>
#include <walker_msgs/GaitEvent.h>
#include <walker_ros_utils/message_bounds.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <new>
#include <set>
#include <stdexcept>

namespace walker_sim {
namespace analysis {
namespace {
std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none" : s;
}

std::string bagTopics(const rosbag::Bag& bag) {
  std::set<std::string> topics;
  rosbag::View all(bag);
  for (const rosbag::ConnectionInfo* c : all.getConnections()) topics.insert(c->topic);
  return joined(std::vector<std::string>(topics.begin(), topics.end()));
}

// The walker's three angles of one message, in walkerJointNames()' order.
JointSample sampleOf(const sensor_msgs::JointState& m, double t, const std::string& where) {
  if (m.position.size() < m.name.size())
    throw std::invalid_argument(where + ": a message has " + std::to_string(m.name.size()) +
                                " joint names but " + std::to_string(m.position.size()) +
                                " positions");
  double angle[3];
  const std::vector<std::string>& needed = walkerJointNames();
  for (size_t j = 0; j < needed.size(); ++j) {
    const auto it = std::find(m.name.begin(), m.name.end(), needed[j]);
    if (it == m.name.end())
      throw std::invalid_argument(where + ": joint '" + needed[j] + "' missing: the message has " +
                                  joined(m.name) + "; the model's URDF has " + joined(needed));
    angle[j] = m.position[static_cast<size_t>(it - m.name.begin())];
  }
  return {t, angle[0], angle[1], angle[2]};
}

// A recorded JointState is checked against its layout before it is built: its declared counts
// must fit its bytes (roscpp's deserialiser would allocate what they claim), within a limit far
// above any robot's joint list.
const walker_ros_utils::MessageLimits kRecordedJointStateLimits{65536, 4096, 4096};

const walker_ros_utils::MessageSchema& jointStateSchema() {
  static const walker_ros_utils::MessageSchema schema = walker_ros_utils::MessageSchema::parse(
      ros::message_traits::datatype<sensor_msgs::JointState>(),
      ros::message_traits::definition<sensor_msgs::JointState>());
  return schema;
}

// "" when the message's bytes hold what it declares; else why not.
std::string checkRecordedBytes(const rosbag::MessageInstance& mi,
                               std::vector<std::uint8_t>* bytes) {
  if (mi.size() > kRecordedJointStateLimits.max_message_bytes)
    return std::to_string(mi.size()) + " bytes: more than the " +
           std::to_string(kRecordedJointStateLimits.max_message_bytes) +
           " bytes a recorded sensor_msgs/JointState may have";
  bytes->resize(mi.size());
  ros::serialization::OStream out(bytes->data(), static_cast<std::uint32_t>(bytes->size()));
  mi.write(out);
  return jointStateSchema().check(bytes->data(), bytes->size(), kRecordedJointStateLimits);
}

// A NaN or infinite angle would pass as a walk of nonsense heel strikes: refused, naming the
// message and its time.
void checkFinite(const JointSample& s, const std::string& where) {
  const double angle[3] = {s.hip_rad, s.inner_knee_rad, s.outer_knee_rad};
  for (size_t j = 0; j < 3; ++j) {
    if (std::isfinite(angle[j])) continue;
    char time[64];
    std::snprintf(time, sizeof time, "%.6f", s.t_s);
    throw std::invalid_argument(where + " (t = " + time + " s): the position of " +
                                walkerJointNames()[j] + " is " +
                                (std::isnan(angle[j]) ? "nan"
                                 : angle[j] > 0       ? "inf"
                                                      : "-inf") +
                                ", not a finite angle");
  }
}
// A regular file that rosbag can open for reading, or an error naming `what`.
void openBag(const std::string& path, const std::string& what, rosbag::Bag* bag) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::invalid_argument(what + ": no such file (or not a regular file)");
  try {
    bag->open(path, rosbag::bagmode::Read);
  } catch (const ros::Exception& e) {
    throw std::invalid_argument(what + ": not a readable bag (" + e.what() + ")");
  }
}
}  // namespace

const std::vector<std::string>& walkerJointNames() {
  static const std::vector<std::string> names(walker_control::kWalkerJointNames.begin(),
                                              walker_control::kWalkerJointNames.end());
  return names;
}

std::vector<JointSample> readJointStatesBag(const std::string& path, const std::string& topic) {
  const std::string what = "--bag " + path;
  rosbag::Bag bag;
  openBag(path, what, &bag);
  std::vector<JointSample> out;
  try {
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    if (view.size() == 0)
      throw std::invalid_argument(what + ": no messages on " + topic + " (the bag has: " +
                                  bagTopics(bag) + "; --joint-states-topic names another)");
    const std::string where = what + ": " + topic;
    std::vector<std::uint8_t> bytes;
    size_t number = 0;
    for (const rosbag::MessageInstance& mi : view) {
      ++number;
      if (mi.getDataType() == ros::message_traits::datatype<sensor_msgs::JointState>()) {
        const std::string refused = checkRecordedBytes(mi, &bytes);
        if (!refused.empty())
          throw std::invalid_argument(where + ": message " + std::to_string(number) +
                                      " (bag time " + std::to_string(mi.getTime().toSec()) +
                                      " s) is not a whole JointState: " + refused);
      }
      const sensor_msgs::JointState::ConstPtr m = mi.instantiate<sensor_msgs::JointState>();
      if (!m)
        throw std::invalid_argument(where + " is of type " + mi.getDataType() +
                                    ", not sensor_msgs/JointState");
      const double t = m->header.stamp.isZero() ? mi.getTime().toSec() : m->header.stamp.toSec();
      out.push_back(sampleOf(*m, t, where));
      checkFinite(out.back(), where + " message #" + std::to_string(number));
    }
  } catch (const ros::Exception& e) {
    throw std::invalid_argument(what + ": cannot read the bag (" + e.what() + ")");
  }
  return out;
}

std::vector<RecordedHeelStrike> readGaitEventsBag(const std::string& path,
                                                  const std::string& topic) {
  const std::string what = "--bag " + path;
  rosbag::Bag bag;
  openBag(path, what, &bag);
  std::vector<RecordedHeelStrike> out;
  const std::string where = what + ": " + topic;
  try {
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    size_t number = 0;
    for (const rosbag::MessageInstance& mi : view) {
      ++number;
      const std::string message = where + " message #" + std::to_string(number);
      if (mi.getDataType() != ros::message_traits::datatype<walker_msgs::GaitEvent>() ||
          mi.getMD5Sum() != ros::message_traits::md5sum<walker_msgs::GaitEvent>())
        throw std::invalid_argument(where + " is of type " + mi.getDataType() +
                                    ", not this build's walker_msgs/GaitEvent");
      walker_msgs::GaitEvent::ConstPtr m;
      try {
        m = mi.instantiate<walker_msgs::GaitEvent>();
      } catch (const ros::Exception& e) {
        throw std::invalid_argument(message + " does not decode (" + e.what() + ")");
      }
      if (!m) throw std::invalid_argument(message + " does not decode");
      if (m->type != walker_msgs::GaitEvent::HEEL_STRIKE) continue;
      const double t = m->header.stamp.isZero() ? mi.getTime().toSec() : m->header.stamp.toSec();
      if (!std::isfinite(m->step_length_m) || !std::isfinite(m->step_duration_s))
        throw std::invalid_argument(message + ": a heel strike of non-finite length or duration");
      if (m->stance_leg > 1)
        throw std::invalid_argument(message + ": stance_leg " + std::to_string(m->stance_leg) +
                                    " is neither inner (0) nor outer (1)");
      out.push_back({t, m->stance_leg == 0 ? Leg::kInner : Leg::kOuter, m->step_length_m,
                     m->step_duration_s});
    }
  } catch (const ros::Exception& e) {
    throw std::invalid_argument(what + ": cannot read the bag (" + e.what() + ")");
  } catch (const std::bad_alloc&) {
    throw std::invalid_argument(where +
                                ": a message does not decode (it declares more than it holds)");
  }
  return out;
}

}  // namespace analysis
}  // namespace walker_sim
