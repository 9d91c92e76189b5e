// A node's parameters as one table (name, type, default, allowed range, unit, what it does),
// ROS-free and header-only: the node reads and checks every parameter from it
// (walker_ros_utils::ParamChecker, walker_ros_utils/param_checks.h), its tests check the shipped
// YAML file against it, and markdownTable() is the parameter table of its README.
#pragma once

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace walker_ros_utils {
enum class ParamType { kNumber, kInteger, kBoolean, kText, kChoice };
enum class ParamBound { kClosed, kOpen };

struct ParamSpec {
  const char* name;  // relative to the node's private namespace, e.g. "calibration/hip_counts"
  ParamType type;
  double default_value;  // number, integer; boolean: 0 or 1
  double lo;             // number, integer
  double hi;
  ParamBound lo_bound;
  ParamBound hi_bound;
  const char* unit;          // number: printed after the range
  const char* default_text;  // text, choice
  const char* choices;       // choice: the allowed words, "a|b|c"
  const char* doc;           // one line: what it does
};

using ParamTable = std::vector<ParamSpec>;

inline ParamSpec numberParam(const char* name, double default_value, double lo, double hi,
                             const char* unit, const char* doc,
                             ParamBound lo_bound = ParamBound::kClosed,
                             ParamBound hi_bound = ParamBound::kClosed) {
  return {name, ParamType::kNumber, default_value, lo, hi, lo_bound, hi_bound, unit, "", "", doc};
}
inline ParamSpec integerParam(const char* name, int default_value, int lo, int hi,
                              const char* doc) {
  ParamSpec s = numberParam(name, default_value, lo, hi, "", doc);
  s.type = ParamType::kInteger;
  return s;
}
inline ParamSpec booleanParam(const char* name, bool default_value, const char* doc) {
  ParamSpec s = numberParam(name, default_value ? 1.0 : 0.0, 0.0, 1.0, "", doc);
  s.type = ParamType::kBoolean;
  return s;
}
inline ParamSpec choiceParam(const char* name, const char* default_value, const char* choices,
                             const char* doc) {
  ParamSpec s = numberParam(name, 0.0, 0.0, 0.0, "", doc);
  s.type = ParamType::kChoice;
  s.default_text = default_value;
  s.choices = choices;
  return s;
}
inline ParamSpec textParam(const char* name, const char* default_value, const char* doc) {
  ParamSpec s = choiceParam(name, default_value, "", doc);
  s.type = ParamType::kText;
  return s;
}

// The entry of `name`; a name the table lacks is a programming error (std::logic_error).
inline const ParamSpec& findParam(const ParamTable& table, const std::string& name) {
  for (const ParamSpec& s : table) {
    if (name == s.name) return s;
  }
  throw std::logic_error("parameter '" + name + "' is not in the node's parameter table");
}

// Numbers and integers: x inside the entry's range (finite); other types: true.
inline bool inRange(const ParamSpec& s, double x) {
  if (s.type != ParamType::kNumber && s.type != ParamType::kInteger) return true;
  if (!std::isfinite(x)) return false;
  const bool above = s.lo_bound == ParamBound::kOpen ? x > s.lo : x >= s.lo;
  const bool below = s.hi_bound == ParamBound::kOpen ? x < s.hi : x <= s.hi;
  return above && below;
}

inline std::vector<std::string> choiceList(const ParamSpec& s) {
  std::vector<std::string> words;
  std::string w;
  for (const char* c = s.choices; *c; ++c) {
    if (*c == '|') {
      words.push_back(w);
      w.clear();
    } else {
      w += *c;
    }
  }
  if (!w.empty() || !words.empty()) words.push_back(w);
  return words;
}

// The range as the error texts print it: "[lo, hi] unit", "(lo, hi]", ...
inline std::string rangeText(double lo, double hi, ParamBound lo_bound, ParamBound hi_bound,
                             const std::string& unit) {
  std::ostringstream s;
  s << (lo_bound == ParamBound::kOpen ? "(" : "[") << lo << ", " << hi
    << (hi_bound == ParamBound::kOpen ? ")" : "]");
  if (!unit.empty()) s << " " << unit;
  return s.str();
}

inline std::string defaultText(const ParamSpec& s) {
  switch (s.type) {
    case ParamType::kNumber: {
      std::ostringstream o;
      o << s.default_value;
      return o.str();
    }
    case ParamType::kInteger:
      return std::to_string(static_cast<long long>(s.default_value));
    case ParamType::kBoolean:
      return s.default_value != 0.0 ? "true" : "false";
    default:
      return std::string("'") + s.default_text + "'";
  }
}

inline std::string allowedText(const ParamSpec& s) {
  switch (s.type) {
    case ParamType::kNumber:
      return rangeText(s.lo, s.hi, s.lo_bound, s.hi_bound, "");
    case ParamType::kInteger:
      return "[" + std::to_string(static_cast<long long>(s.lo)) + ", " +
             std::to_string(static_cast<long long>(s.hi)) + "]";
    case ParamType::kBoolean:
      return "true, false";
    case ParamType::kChoice: {
      std::string r;
      for (const auto& w : choiceList(s)) r += (r.empty() ? "" : ", ") + w;
      return r;
    }
    default:
      return "a string";
  }
}

// The README's table: | name | default | allowed | unit | what it does |, one row per entry.
inline std::string markdownTable(const ParamTable& table) {
  std::string t = "| parameter | default | allowed | unit | what it does |\n";
  t += "|---|---|---|---|---|\n";
  for (const ParamSpec& s : table) {
    t += std::string("| `") + s.name + "` | " + defaultText(s) + " | " + allowedText(s) + " | " +
         s.unit + " | " + s.doc + " |\n";
  }
  return t;
}

}  // namespace walker_ros_utils
