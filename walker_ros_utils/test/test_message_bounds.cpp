// A serialised message checked against its layout before it is built (message_bounds.h): the
// hostile messages of issue 16 (a 59-byte JointState claiming 125,000,000 positions, a 20-byte one
// claiming 2^25 names, a 75-byte one whose 536,870,913 positions wrap 8 x n to 8 in 32 bits) are
// refused naming the field, valid messages pass, and the definitions of the suite's types parse.
#include <gtest/gtest.h>
#include <ros/serialization.h>
#include <sensor_msgs/JointState.h>
#include <visualization_msgs/MarkerArray.h>

#include <cstring>
#include <stdexcept>
#include <vector>

#include "walker_ros_utils/message_bounds.h"

namespace walker_ros_utils {
namespace {

template <class M>
MessageSchema schemaOf() {
  return MessageSchema::parse(ros::message_traits::datatype<M>(),
                              ros::message_traits::definition<M>());
}

template <class M>
std::vector<std::uint8_t> serialised(const M& m) {
  std::vector<std::uint8_t> bytes(ros::serialization::serializationLength(m));
  ros::serialization::OStream out(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::serialize(out, m);
  return bytes;
}

// Little-endian bytes of a hand-built message.
struct Bytes {
  std::vector<std::uint8_t> b;
  Bytes& u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    return *this;
  }
  Bytes& zeros(std::size_t n) {
    b.insert(b.end(), n, 0);
    return *this;
  }
  Bytes& text(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
    return *this;
  }
  // header: seq, stamp, frame_id ""
  Bytes& header() { return u32(1).u32(0).u32(0).u32(0); }
};

sensor_msgs::JointState walkerJointState() {
  sensor_msgs::JointState js;
  js.header.stamp.fromSec(17.0);
  js.name = {"hip", "inner_knee", "outer_knee"};
  js.position = {0.1, -0.02, 0.3};
  js.velocity = {1.0, 2.0, 3.0};
  js.effort = {4.0, 0.0, 0.0};
  return js;
}

TEST(MessageBounds, AValidJointStatePasses) {
  const MessageSchema schema = schemaOf<sensor_msgs::JointState>();
  const std::vector<std::uint8_t> bytes = serialised(walkerJointState());
  EXPECT_EQ(schema.check(bytes.data(), bytes.size(), MessageLimits()), "");
  EXPECT_EQ(schema.minimumBytes(), 16u + 4 * 4);  // header (3 fields) + four empty arrays
}

TEST(MessageBounds, A59ByteJointStateClaiming125MillionPositionsIsRefused) {
  Bytes m;
  m.header().u32(1).text("hip").u32(125000000);
  m.zeros(59 - m.b.size());
  ASSERT_EQ(m.b.size(), 59u);
  const std::string why =
      schemaOf<sensor_msgs::JointState>().check(m.b.data(), m.b.size(), MessageLimits());
  EXPECT_NE(why.find("position: 125000000 float64 elements declared"), std::string::npos) << why;
}

TEST(MessageBounds, A20ByteJointStateClaiming2To25NamesIsRefused) {
  Bytes m;
  m.header().u32(1u << 25);
  ASSERT_EQ(m.b.size(), 20u);
  MessageLimits generous;
  generous.max_array_elements = 1u << 30;  // the bytes refuse it, whatever the element limit
  const std::string why =
      schemaOf<sensor_msgs::JointState>().check(m.b.data(), m.b.size(), generous);
  EXPECT_NE(
      why.find("name: 33554432 string elements declared (at least 134217728 bytes), 0 bytes left"),
      std::string::npos)
      << why;
}

TEST(MessageBounds, A75ByteJointStateWhosePositionCountWrapsIn32BitsIsRefused) {
  // 8 x 536870913 = 2^32 + 8: roscpp's 32-bit size computation wraps to 8 bytes.
  Bytes m;
  m.header().u32(0).u32(536870913).zeros(8).u32(0).u32(0);
  m.zeros(75 - m.b.size());
  ASSERT_EQ(m.b.size(), 75u);
  MessageLimits generous;
  generous.max_array_elements = 1u << 30;
  const std::string why =
      schemaOf<sensor_msgs::JointState>().check(m.b.data(), m.b.size(), generous);
  EXPECT_NE(why.find("position: 536870913 float64 elements declared (at least 4294967304 bytes)"),
            std::string::npos)
      << why;
}

TEST(MessageBounds, AMessageOverTheTopicsLimitIsRefusedBeforeItIsRead) {
  sensor_msgs::JointState js = walkerJointState();
  js.position.assign(10000, 0.0);
  const std::vector<std::uint8_t> bytes = serialised(js);
  const std::string why =
      schemaOf<sensor_msgs::JointState>().check(bytes.data(), bytes.size(), MessageLimits());
  EXPECT_NE(why.find("more than the 4096 bytes allowed for a sensor_msgs/JointState"),
            std::string::npos)
      << why;
}

TEST(MessageBounds, ArrayAndStringLimitsHoldWithinTheBytes) {
  sensor_msgs::JointState js = walkerJointState();
  js.position.assign(300, 0.0);
  std::vector<std::uint8_t> bytes = serialised(js);
  MessageLimits limits;
  limits.max_array_elements = 100;
  EXPECT_NE(schemaOf<sensor_msgs::JointState>()
                .check(bytes.data(), bytes.size(), limits)
                .find("position: 300 float64 elements declared, more than the 100 allowed"),
            std::string::npos);
  js = walkerJointState();
  js.name[1] = std::string(200, 'k');
  bytes = serialised(js);
  limits = MessageLimits();
  limits.max_string_bytes = 64;
  EXPECT_NE(schemaOf<sensor_msgs::JointState>()
                .check(bytes.data(), bytes.size(), limits)
                .find("name[1]: a string of 200 bytes declared, more than the 64 allowed"),
            std::string::npos);
}

TEST(MessageBounds, TruncatedAndTrailingBytesAreRefused) {
  const MessageSchema schema = schemaOf<sensor_msgs::JointState>();
  std::vector<std::uint8_t> bytes = serialised(walkerJointState());
  for (std::size_t n = 0; n < bytes.size(); ++n)
    EXPECT_NE(schema.check(bytes.data(), n, MessageLimits()), "") << n << " bytes";
  bytes.push_back(0);
  EXPECT_NE(schema.check(bytes.data(), bytes.size(), MessageLimits()).find("1 bytes left over"),
            std::string::npos);
}

TEST(MessageBounds, NestedTypesAndFixedArraysParse) {
  visualization_msgs::MarkerArray array;
  array.markers.resize(3);
  array.markers[1].points.resize(5);
  array.markers[2].text = "phase 1";
  const std::vector<std::uint8_t> bytes = serialised(array);
  const MessageSchema schema = schemaOf<visualization_msgs::MarkerArray>();
  MessageLimits limits;
  limits.max_message_bytes = 1 << 20;
  EXPECT_EQ(schema.check(bytes.data(), bytes.size(), limits), "");
  // One byte short anywhere inside is refused.
  EXPECT_NE(schema.check(bytes.data(), bytes.size() - 1, limits), "");
}

TEST(MessageBounds, ABadDefinitionIsRefusedNamingTheLine) {
  EXPECT_THROW(MessageSchema::parse("a/B", "float64 x\nMissing y\n"), std::invalid_argument);
  EXPECT_THROW(MessageSchema::parse("a/B", "float64 x y\n"), std::invalid_argument);
  EXPECT_THROW(MessageSchema::parse("a/B", "a/B self\n"), std::invalid_argument);
  try {
    MessageSchema::parse("a/B", "float64[x] v\n");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("line 1"), std::string::npos) << e.what();
  }
  // Constants and comments are not fields (a '#' inside a string constant included).
  const MessageSchema s =
      MessageSchema::parse("a/B", "uint8 K=1\nstring S=a#b\n# c\nuint8 v # d\n");
  const std::uint8_t one = 7;
  EXPECT_EQ(s.check(&one, 1, MessageLimits()), "");
}

TEST(MessageBounds, AnArrayOfEmptyElementsIsBoundedByTheElementLimit) {
  const MessageSchema s = MessageSchema::parse("a/B", "a/E[] e\n================\nMSG: a/E\n");
  Bytes m;
  m.u32(4000000000u);
  MessageLimits limits;
  EXPECT_NE(s.check(m.b.data(), m.b.size(), limits).find("more than the 100000 allowed"),
            std::string::npos);
}

}  // namespace
}  // namespace walker_ros_utils
