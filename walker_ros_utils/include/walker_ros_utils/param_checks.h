// Fail-fast parameter reading for the walker nodes (in the manner of the UR driver's
// hardware_interface): every parameter is read once at start, checked against its allowed
// range, and a bad one is reported with its resolved name, the value found and what is allowed.
// Collects all errors, so one start shows every bad parameter. A node's parameters stand in one
// table (walker_ros_utils/param_table.h): the overloads taking a ParamSpec read them from it.
#pragma once

#include <ros/node_handle.h>
#include <ros/param.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include <set>
#include <string>
#include <vector>

#include "walker_ros_utils/param_table.h"

namespace walker_ros_utils {
class ParamChecker {
 public:
  explicit ParamChecker(const ros::NodeHandle& nh) : nh_(nh) {}

  using Bound = ParamBound;
  static constexpr Bound kClosed = ParamBound::kClosed;
  static constexpr Bound kOpen = ParamBound::kOpen;

  // A number in [lo, hi] (or with open ends); unit is printed with the range.
  double number(const std::string& name, double default_value, double lo, double hi,
                const std::string& unit, Bound lo_bound = kClosed, Bound hi_bound = kClosed);
  int integer(const std::string& name, int default_value, int lo, int hi);
  bool boolean(const std::string& name, bool default_value);
  // One of the allowed words.
  std::string choice(const std::string& name, const std::string& default_value,
                     const std::vector<std::string>& allowed);
  std::string text(const std::string& name, const std::string& default_value);

  // The same from a table entry (its name, default, range and unit); number() and integer()
  // with a default computed at run time (e.g. from another parameter) take it second. The
  // entry's type must match (std::logic_error otherwise).
  double number(const ParamSpec& spec) { return number(spec, spec.default_value); }
  double number(const ParamSpec& spec, double default_value);
  int integer(const ParamSpec& spec) { return integer(spec, static_cast<int>(spec.default_value)); }
  int integer(const ParamSpec& spec, int default_value);
  bool boolean(const ParamSpec& spec);
  std::string text(const ParamSpec& spec);
  std::string choice(const ParamSpec& spec);

  // Record an error found by a check across parameters.
  void fail(const std::string& name, const std::string& message);

  bool ok() const { return errors_.empty(); }
  const std::vector<std::string>& errors() const { return errors_; }
  std::string errorText() const;  // one line per error
  std::string resolved(const std::string& name) const { return nh_.resolveName(name); }

  // Private parameters present but never read (typos): their resolved names.
  std::vector<std::string> unknownParameters() const;
  // The names read so far (resolved).
  const std::set<std::string>& readParameters() const { return read_; }

 private:
  static void expect(const ParamSpec& spec, ParamType type) {
    if (spec.type != type)
      throw std::logic_error(std::string("parameter '") + spec.name + "' read as another type");
  }

  bool fetch(const std::string& name, XmlRpc::XmlRpcValue* value);

  ros::NodeHandle nh_;
  std::vector<std::string> errors_;
  std::set<std::string> read_;
};

// ---- implementation (header-only, so that walker_sim uses it without linking ROS into the core)
namespace detail {
inline std::string range(double lo, double hi, ParamChecker::Bound lo_bound,
                         ParamChecker::Bound hi_bound, const std::string& unit) {
  return rangeText(lo, hi, lo_bound, hi_bound, unit);
}

inline const char* typeName(const XmlRpc::XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return "a boolean";
    case XmlRpc::XmlRpcValue::TypeInt:
      return "an integer";
    case XmlRpc::XmlRpcValue::TypeDouble:
      return "a number";
    case XmlRpc::XmlRpcValue::TypeString:
      return "a string";
    case XmlRpc::XmlRpcValue::TypeArray:
      return "a list";
    case XmlRpc::XmlRpcValue::TypeStruct:
      return "a dictionary";
    default:
      return "of another type";
  }
}
}  // namespace detail

inline bool ParamChecker::fetch(const std::string& name, XmlRpc::XmlRpcValue* value) {
  read_.insert(resolved(name));
  if (!nh_.hasParam(name)) return false;
  return nh_.getParam(name, *value);
}

inline void ParamChecker::fail(const std::string& name, const std::string& message) {
  errors_.push_back("parameter " + resolved(name) + " " + message);
}

inline double ParamChecker::number(const std::string& name, double default_value, double lo,
                                   double hi, const std::string& unit, Bound lo_bound,
                                   Bound hi_bound) {
  XmlRpc::XmlRpcValue v;
  double x = default_value;
  if (fetch(name, &v)) {
    if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble)
      x = static_cast<double>(v);
    else if (v.getType() == XmlRpc::XmlRpcValue::TypeInt)
      x = static_cast<int>(v);
    else {
      fail(name, std::string("must be a number in ") +
                     detail::range(lo, hi, lo_bound, hi_bound, unit) + ", got " +
                     detail::typeName(v));
      return default_value;
    }
  }
  const bool above = lo_bound == kOpen ? x > lo : x >= lo;
  const bool below = hi_bound == kOpen ? x < hi : x <= hi;
  if (!std::isfinite(x) || !above || !below) {
    std::ostringstream s;
    s << "= " << x << " is out of range: allowed "
      << detail::range(lo, hi, lo_bound, hi_bound, unit);
    fail(name, s.str());
    return default_value;
  }
  return x;
}

inline int ParamChecker::integer(const std::string& name, int default_value, int lo, int hi) {
  XmlRpc::XmlRpcValue v;
  int x = default_value;
  if (fetch(name, &v)) {
    if (v.getType() != XmlRpc::XmlRpcValue::TypeInt) {
      fail(name, std::string("must be an integer in [") + std::to_string(lo) + ", " +
                     std::to_string(hi) + "], got " + detail::typeName(v));
      return default_value;
    }
    x = static_cast<int>(v);
  }
  if (x < lo || x > hi) {
    fail(name, "= " + std::to_string(x) + " is out of range: allowed [" + std::to_string(lo) +
                   ", " + std::to_string(hi) + "]");
    return default_value;
  }
  return x;
}

inline bool ParamChecker::boolean(const std::string& name, bool default_value) {
  XmlRpc::XmlRpcValue v;
  if (!fetch(name, &v)) return default_value;
  if (v.getType() != XmlRpc::XmlRpcValue::TypeBoolean) {
    fail(name, std::string("must be true or false, got ") + detail::typeName(v));
    return default_value;
  }
  return static_cast<bool>(v);
}

inline std::string ParamChecker::text(const std::string& name, const std::string& default_value) {
  XmlRpc::XmlRpcValue v;
  if (!fetch(name, &v)) return default_value;
  if (v.getType() != XmlRpc::XmlRpcValue::TypeString) {
    fail(name, std::string("must be a string, got ") + detail::typeName(v));
    return default_value;
  }
  return static_cast<std::string>(v);
}

inline std::string ParamChecker::choice(const std::string& name, const std::string& default_value,
                                        const std::vector<std::string>& allowed) {
  std::string joined;
  for (const auto& a : allowed) joined += (joined.empty() ? "" : "|") + a;
  XmlRpc::XmlRpcValue v;
  if (!fetch(name, &v)) return default_value;
  if (v.getType() != XmlRpc::XmlRpcValue::TypeString) {
    fail(name, std::string("must be one of ") + joined + ", got " + detail::typeName(v));
    return default_value;
  }
  const std::string x = static_cast<std::string>(v);
  if (std::find(allowed.begin(), allowed.end(), x) == allowed.end()) {
    fail(name, "= '" + x + "' is not allowed: use one of " + joined);
    return default_value;
  }
  return x;
}

inline double ParamChecker::number(const ParamSpec& spec, double default_value) {
  expect(spec, ParamType::kNumber);
  return number(spec.name, default_value, spec.lo, spec.hi, spec.unit, spec.lo_bound,
                spec.hi_bound);
}

inline int ParamChecker::integer(const ParamSpec& spec, int default_value) {
  expect(spec, ParamType::kInteger);
  return integer(spec.name, default_value, static_cast<int>(spec.lo), static_cast<int>(spec.hi));
}

inline bool ParamChecker::boolean(const ParamSpec& spec) {
  expect(spec, ParamType::kBoolean);
  return boolean(spec.name, spec.default_value != 0.0);
}

inline std::string ParamChecker::text(const ParamSpec& spec) {
  expect(spec, ParamType::kText);
  return text(spec.name, spec.default_text);
}

inline std::string ParamChecker::choice(const ParamSpec& spec) {
  expect(spec, ParamType::kChoice);
  return choice(spec.name, spec.default_text, choiceList(spec));
}

// What a node logs (FATAL) when its parameters are bad: "<node>: bad parameters, not starting: "
// and the error in one line, or one line for each of several errors (ParamChecker::errorText).
inline std::string notStartingBecause(const std::string& node, const std::string& error_text) {
  const bool several = error_text.find('\n') != std::string::npos;
  return node + ": bad parameters, not starting:" + (several ? "\n" : " ") + error_text;
}

inline std::string ParamChecker::errorText() const {
  std::string s;
  for (const auto& e : errors_) s += (s.empty() ? "" : "\n") + e;
  return s;
}

inline std::vector<std::string> ParamChecker::unknownParameters() const {
  std::vector<std::string> names, unknown;
  if (!ros::param::getParamNames(names)) return unknown;
  std::string prefix = nh_.getNamespace();
  if (prefix.empty() || prefix.back() != '/') prefix += '/';
  for (const auto& n : names) {
    if (n.compare(0, prefix.size(), prefix) != 0) continue;
    // Only direct children; nested namespaces (e.g. dynamic_reconfigure's) are not ours.
    const std::string rest = n.substr(prefix.size());
    if (rest.find('/') != std::string::npos) continue;
    if (!read_.count(n)) unknown.push_back(n);
  }
  return unknown;
}

}  // namespace walker_ros_utils
