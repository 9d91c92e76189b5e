// The checks the nodes' tests run on their parameter tables (walker_ros_utils/param_table.h),
// ROS-free and header-only: the table itself (a range and a default inside it for every entry),
// the shipped YAML file (every key in the table, every value of its type, in range and equal to
// the table's default), the README (the table as markdownTable() prints it), and the bad values
// that make a node refuse to start, with the error text each one must produce.
#pragma once

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "walker_ros_utils/own_executable.h"  // siblingExecutable
#include "walker_ros_utils/param_table.h"

namespace walker_ros_utils {
namespace param_checks_detail {
inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

inline std::string format(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

inline bool parseNumber(const std::string& text, double* x) {
  if (text.empty()) return false;
  char* end = nullptr;
  *x = std::strtod(text.c_str(), &end);
  return end && *end == '\0';
}
}  // namespace param_checks_detail

// "" or one line per problem: a name twice, a number without a range, a default outside it.
inline std::string checkParamTable(const ParamTable& table) {
  std::string problems;
  std::set<std::string> names;
  for (const ParamSpec& s : table) {
    const std::string name = s.name;
    if (!names.insert(name).second) problems += name + ": in the table twice\n";
    if (std::string(s.doc).empty()) problems += name + ": no doc line\n";
    if (s.type == ParamType::kNumber || s.type == ParamType::kInteger) {
      if (!(s.lo < s.hi)) problems += name + ": an empty range\n";
      if (!inRange(s, s.default_value))
        problems += name + ": the default " + param_checks_detail::format(s.default_value) +
                    " is outside " + allowedText(s) + "\n";
    }
    if (s.type == ParamType::kChoice) {
      bool found = false;
      for (const auto& w : choiceList(s)) found = found || w == s.default_text;
      if (!found) problems += name + ": the default '" + s.default_text + "' is not a choice\n";
    }
  }
  return problems;
}

// "" or one line per problem of the table's bindings: a row neither bound to a field of Options
// (ParamSpec::to, ParamSpec::set: readTable() reads it) nor in `special`, the node's explicit list
// of the rows it reads itself; a special row that is bound; a special name not in the table. So a
// row added to a node's table without a binding (or a reason) fails the node's table test.
template <class Options>
std::string checkBindings(const ParamTable& table, const std::set<std::string>& special) {
  std::string problems;
  std::set<std::string> names;
  for (const ParamSpec& s : table) {
    const std::string name = s.name;
    names.insert(name);
    const bool is_special = special.count(name) > 0;
    if (s.bound() && !s.boundTo<Options>())
      problems += name + ": bound to a field of another struct than the node's options\n";
    if (!s.bound() && !is_special)
      problems += name + ": neither bound to a field of the node's options nor a special row\n";
    if (s.bound() && is_special) problems += name + ": a special row, yet bound\n";
  }
  for (const auto& name : special) {
    if (!names.count(name)) problems += name + ": a special row that is not in the table\n";
  }
  return problems;
}

// A YAML file of scalars, as the walker's config files are: "key: value  # comment", and one level
// of nesting ("calibration:" then indented keys, read as "calibration/key"). Quoted strings lose
// their quotes.
inline std::map<std::string, std::string> readFlatYaml(const std::string& path,
                                                       std::string* error) {
  std::map<std::string, std::string> values;
  std::ifstream in(path);
  if (!in) {
    *error = "cannot read " + path;
    return values;
  }
  std::string line, section;
  while (std::getline(in, line)) {
    // A comment starts at a '#' outside quotes.
    bool quoted = false;
    char quote = 0;
    std::size_t cut = line.size();
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted) {
        if (c == quote) quoted = false;
      } else if (c == '"' || c == '\'') {
        quoted = true;
        quote = c;
      } else if (c == '#') {
        cut = i;
        break;
      }
    }
    const std::string content = line.substr(0, cut);
    if (param_checks_detail::trim(content).empty()) continue;
    const bool indented = content[0] == ' ' || content[0] == '\t';
    const auto colon = content.find(':');
    if (colon == std::string::npos) {
      *error += path + ": cannot read the line '" + line + "'\n";
      continue;
    }
    const std::string key = param_checks_detail::trim(content.substr(0, colon));
    std::string value = param_checks_detail::trim(content.substr(colon + 1));
    if (value.size() >= 2 && (value[0] == '"' || value[0] == '\'') && value.back() == value[0])
      value = value.substr(1, value.size() - 2);
    if (!indented) section.clear();
    if (value.empty() && !indented) {
      section = key;  // a nested map follows
      continue;
    }
    values[section.empty() ? key : section + "/" + key] = value;
  }
  return values;
}

// "" or one line per problem of the file against the table. allowed_differences: keys whose value
// in the file may differ from the table's default (it must still be of the type and in range).
inline std::string checkYamlAgainstTable(const ParamTable& table, const std::string& path,
                                         const std::set<std::string>& allowed_differences = {}) {
  std::string problems;
  const auto values = readFlatYaml(path, &problems);
  for (const auto& kv : values) {
    const std::string& key = kv.first;
    const std::string& v = kv.second;
    const ParamSpec* spec = nullptr;
    for (const ParamSpec& s : table)
      if (key == s.name) spec = &s;
    if (!spec) {
      problems += path + ": " + key + " is not a parameter of the node's table\n";
      continue;
    }
    const bool may_differ = allowed_differences.count(key) > 0;
    double x = 0.0;
    switch (spec->type) {
      case ParamType::kNumber:
      case ParamType::kInteger:
        if (!param_checks_detail::parseNumber(v, &x) ||
            (spec->type == ParamType::kInteger && x != std::floor(x))) {
          problems += path + ": " + key + ": '" + v + "' is not " +
                      (spec->type == ParamType::kInteger ? "an integer" : "a number") + "\n";
        } else if (!inRange(*spec, x)) {
          problems += path + ": " + key + " = " + v + " is outside " + allowedText(*spec) + "\n";
        } else if (!may_differ && x != spec->default_value) {
          problems += path + ": " + key + " = " + v + ", the table's default is " +
                      defaultText(*spec) + "\n";
        }
        break;
      case ParamType::kBoolean:
        if (v != "true" && v != "false")
          problems += path + ": " + key + ": '" + v + "' is not true or false\n";
        else if (!may_differ && (v == "true") != (spec->default_value != 0.0))
          problems += path + ": " + key + " = " + v + ", the table's default is " +
                      defaultText(*spec) + "\n";
        break;
      default: {
        bool allowed = spec->type != ParamType::kChoice;
        for (const auto& w : choiceList(*spec)) allowed = allowed || w == v;
        if (!allowed)
          problems +=
              path + ": " + key + " = '" + v + "' is not one of " + allowedText(*spec) + "\n";
        else if (!may_differ && v != spec->default_text)
          problems += path + ": " + key + " = '" + v + "', the table's default is " +
                      defaultText(*spec) + "\n";
      }
    }
  }
  return problems;
}

// "" when `readme` holds markdownTable(table) verbatim (and so every name); else what it lacks.
inline std::string checkDocumented(const ParamTable& table, const std::string& readme_text,
                                   const std::string& readme_name) {
  const std::string expected = markdownTable(table);
  if (readme_text.find(expected) != std::string::npos) return "";
  std::string problems;
  for (const ParamSpec& s : table) {
    if (readme_text.find(std::string("`") + s.name + "`") == std::string::npos)
      problems += readme_name + " does not name `" + s.name + "`\n";
  }
  return problems + readme_name + " does not hold the parameter table as it is now:\n" + expected;
}

inline std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A value for each entry that the node must refuse, as a command-line argument "_name:=value",
// with the text its error must contain (after "parameter <resolved name> "). Text entries get an
// integer ("must be a string"); skip: names whose reading is not the table's (e.g. a list).
struct BadValue {
  std::string arg;
  std::string expected;  // "parameter /node/name = 2000 is out of range: allowed [1, 1000] Hz"
};

inline std::vector<BadValue> badValues(const ParamTable& table, const std::string& node_name,
                                       const std::set<std::string>& skip = {}) {
  using param_checks_detail::format;
  std::vector<BadValue> bad;
  for (const ParamSpec& s : table) {
    if (skip.count(s.name)) continue;
    const std::string prefix = "parameter " + node_name + "/" + s.name + " ";
    BadValue b;
    switch (s.type) {
      case ParamType::kNumber: {
        const double v = s.hi + (s.hi != 0.0 ? std::fabs(s.hi) : 1.0);
        b.arg = format(v);
        b.expected = prefix + "= " + format(std::strtod(b.arg.c_str(), nullptr)) +
                     " is out of range: allowed " +
                     rangeText(s.lo, s.hi, s.lo_bound, s.hi_bound, s.unit);
        break;
      }
      case ParamType::kInteger:
        if (s.hi < 2147483647.0 || s.lo > -2147483648.0) {
          const long long v = s.hi < 2147483647.0 ? static_cast<long long>(s.hi) + 1
                                                  : static_cast<long long>(s.lo) - 1;
          b.arg = std::to_string(v);
          b.expected = prefix + "= " + b.arg + " is out of range: allowed " + allowedText(s);
        } else {
          b.arg = "0.5";
          b.expected = prefix + "must be an integer in " + allowedText(s) + ", got a number";
        }
        break;
      case ParamType::kBoolean:
        b.arg = "7";
        b.expected = prefix + "must be true or false, got an integer";
        break;
      case ParamType::kChoice:
        b.arg = "no_such_choice";
        b.expected = prefix + "= 'no_such_choice' is not allowed: use one of " + s.choices;
        break;
      case ParamType::kText:
        b.arg = "5";
        b.expected = prefix + "must be a string, got an integer";
        break;
    }
    b.arg = std::string("_") + s.name + ":=" + b.arg;
    bad.push_back(b);
  }
  return bad;
}

// Runs `exe args...` (POSIX) for at most timeout_s; returns its exit status (-1: killed or not
// run) and appends what it wrote to stdout and stderr to *output.
inline int runCapturing(const std::string& exe, const std::vector<std::string>& args,
                        std::string* output, double timeout_s = 20.0) {
  int fds[2];
  if (pipe(fds) != 0) return -1;
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], 1);
    dup2(fds[1], 2);
    close(fds[0]);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(exe.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  close(fds[1]);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  char buf[4096];
  for (;;) {
    pollfd p{fds[0], POLLIN, 0};
    if (poll(&p, 1, 100) > 0) {
      const ssize_t n = read(fds[0], buf, sizeof(buf));
      if (n <= 0) break;
      output->append(buf, static_cast<std::size_t>(n));
    }
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      break;
    }
  }
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Starts `exe` (beside this test's executable) as `node` (a full name, "/table_x") with a bad
// value of every entry of `table` but `skip` at once: "" when it exits with 1 and names each with
// its full name and range, else what went wrong and the node's output.
inline std::string whyBadValuesNotRefused(const std::string& exe, const std::string& node,
                                          const ParamTable& table,
                                          const std::set<std::string>& skip = {},
                                          double timeout_s = 30.0) {
  const std::vector<BadValue> bad = badValues(table, node, skip);
  std::vector<std::string> args{"__name:=" + node.substr(1)};
  for (const auto& b : bad) args.push_back(b.arg);
  std::string out;
  const int status = runCapturing(siblingExecutable(exe), args, &out, timeout_s);
  std::string problems;
  if (status != 1) problems += exe + " exited with " + std::to_string(status) + ", not 1\n";
  for (const auto& b : bad) {
    if (out.find(b.expected) == std::string::npos)
      problems += b.arg + ": '" + b.expected + "' not in the output\n";
  }
  return problems.empty() ? "" : problems + "output:\n" + out;
}

}  // namespace walker_ros_utils
