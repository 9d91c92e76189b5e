// Fail-fast parameter reading for the walker nodes (in the manner of the UR driver's
// hardware_interface): every parameter is read once at start, checked against its allowed
// range, and a bad one is reported with its resolved name, the value found and what is allowed.
// Collects all errors, so one start shows every bad parameter.
#pragma once

#include <ros/node_handle.h>
#include <ros/param.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include <set>
#include <string>
#include <vector>

namespace walker_control {
class ParamChecker {
 public:
  explicit ParamChecker(const ros::NodeHandle& nh) : nh_(nh) {}

  enum Bound { kClosed, kOpen };

  // A number in [lo, hi] (or with open ends); unit is printed with the range.
  double number(const std::string& name, double default_value, double lo, double hi,
                const std::string& unit, Bound lo_bound = kClosed, Bound hi_bound = kClosed);
  int integer(const std::string& name, int default_value, int lo, int hi);
  bool boolean(const std::string& name, bool default_value);
  // One of the allowed words.
  std::string choice(const std::string& name, const std::string& default_value,
                     const std::vector<std::string>& allowed);
  std::string text(const std::string& name, const std::string& default_value);

  // Record an error found by a check across parameters.
  void fail(const std::string& name, const std::string& message);

  bool ok() const { return errors_.empty(); }
  const std::vector<std::string>& errors() const { return errors_; }
  std::string errorText() const;  // one line per error
  std::string resolved(const std::string& name) const { return nh_.resolveName(name); }

  // Private parameters present but never read (typos): their resolved names.
  std::vector<std::string> unknownParameters() const;

 private:
  bool fetch(const std::string& name, XmlRpc::XmlRpcValue* value);

  ros::NodeHandle nh_;
  std::vector<std::string> errors_;
  std::set<std::string> read_;
};

// ---- implementation (header-only, so that walker_sim uses it without linking ROS into the core)
namespace detail {
inline std::string range(double lo, double hi, ParamChecker::Bound lo_bound,
                         ParamChecker::Bound hi_bound, const std::string& unit) {
  std::ostringstream s;
  s << (lo_bound == ParamChecker::kOpen ? "(" : "[") << lo << ", " << hi
    << (hi_bound == ParamChecker::kOpen ? ")" : "]");
  if (!unit.empty()) s << " " << unit;
  return s.str();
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

}  // namespace walker_control
