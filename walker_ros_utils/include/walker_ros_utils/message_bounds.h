// walker_ros_utils/message_bounds.h: checks a serialised ROS message against its type's layout
// and a per-topic limit before anything is built from it (ROS-free: the standard library only).
//
// roscpp's deserialiser resizes a vector to the count on the wire before it checks that the bytes
// are there (and for fixed-size elements computes `sizeof(T) * count` in 32 bits, which wraps), so
// a message of a few dozen bytes can make a subscriber allocate and zero gigabytes. Here every
// declared count and length is held against the bytes that remain (in 64-bit arithmetic) and
// against the limits, and the message must end exactly where its bytes end; only a message that
// passes is deserialised. Deserialising a message that passed allocates at most a small multiple
// of its size: each element of a variable-length array takes at least one byte on the wire, or
// (for element types of no bytes at all) is counted against `max_array_elements`.
//
// The layout comes from the message definition as ROS carries it (ros::message_traits::definition,
// a connection header's "message_definition", a bag's connection record): the type's own fields,
// then each nested type after a line of '=' and "MSG: package/Type".
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace walker_ros_utils {

struct MessageLimits {
  std::size_t max_message_bytes = 4096;       // the whole serialised message
  std::uint64_t max_array_elements = 100000;  // any one variable-length array
  std::uint64_t max_string_bytes = 4096;      // any one string
};

class MessageSchema {
 public:
  // The layout of `datatype` ("pkg/Type") from its full definition text. Throws
  // std::invalid_argument naming the line when the text is not a message definition, names a
  // type it does not define, or nests types in a cycle.
  static MessageSchema parse(const std::string& datatype, const std::string& definition);

  // "" when [data, data + size) is exactly one message of this type within `limits`; else one
  // line naming the field and what is wrong ("position: 125000000 float64 declared, 43 bytes
  // left"). Never reads outside the bytes, never allocates more than the error text.
  std::string check(const std::uint8_t* data, std::size_t size, const MessageLimits& limits) const;

  const std::string& datatype() const { return datatype_; }
  // The smallest serialised size of a message of this type (every variable part empty).
  std::uint64_t minimumBytes() const;

 private:
  enum class Kind : std::uint8_t { kFixed, kString, kMessage };
  enum class Arity : std::uint8_t { kOne, kFixedArray, kVariableArray };
  struct Field {
    std::string name;
    std::string type_name;  // as written, for error texts ("float64", "geometry_msgs/Point")
    Kind kind = Kind::kFixed;
    std::uint32_t fixed_bytes = 0;  // kFixed: the primitive's size
    std::size_t message = 0;        // kMessage: index into types_
    Arity arity = Arity::kOne;
    std::uint64_t array_length = 0;  // kFixedArray
  };
  struct Type {
    std::string name;
    std::vector<Field> fields;
    // When every field has a fixed size: that size (the type is skipped, not walked).
    bool fixed_size = false;
    std::uint64_t size_bytes = 0;  // fixed_size: the size; else the minimum
  };
  struct Cursor;

  std::string checkType(std::size_t type, Cursor* cursor, const MessageLimits& limits,
                        const std::string& path, int depth) const;
  std::string checkField(const Field& field, Cursor* cursor, const MessageLimits& limits,
                         const std::string& path, int depth) const;
  std::string checkOne(const Field& field, Cursor* cursor, const MessageLimits& limits,
                       const std::string& path, int depth) const;
  std::uint64_t elementMinimumBytes(const Field& field) const;

  std::string datatype_;
  std::vector<Type> types_;  // types_[0] is the message itself
};

}  // namespace walker_ros_utils
