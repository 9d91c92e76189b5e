// A parameter table whose rows carry their fields (param_table.h: ParamSpec::to, ParamSpec::set),
// read by readTable() into the node's options struct in the table's order, without ROS: a fake
// checker stands for ParamChecker (the values a node was started with, else the rows' defaults).
// And checkBindings (param_table_checks.h): a row neither bound nor special is found.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "walker_ros_utils/param_table.h"
#include "walker_ros_utils/param_table_checks.h"

namespace {
using walker_ros_utils::booleanParam;
using walker_ros_utils::checkBindings;
using walker_ros_utils::choiceParam;
using walker_ros_utils::integerParam;
using walker_ros_utils::numberParam;
using walker_ros_utils::ParamHooks;
using walker_ros_utils::ParamSpec;
using walker_ros_utils::ParamTable;
using walker_ros_utils::readTable;
using walker_ros_utils::textParam;

enum class Mode { kRealtime, kLockstep };

struct Inner {
  double gain = -1.0;
  Mode mode = Mode::kRealtime;
  int counts[2] = {-1, -1};
};

struct Options {
  Mode mode = Mode::kRealtime;
  double rate_hz = -1.0;
  unsigned timeout_us = 0;  // the parameter is in seconds
  double timeout_ms = -1.0;
  int count = -1;
  bool flag = false;
  std::string frame;
  std::string stance;
  Inner inner;                     // fields of a member, an element of an array
  std::vector<std::string> names;  // a text row split by a setter
  double special = -1.0;           // read by a hook
};

// ParamChecker's interface: the value given for a row, else the row's default.
class FakeChecker {
 public:
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> texts;
  std::vector<std::string> read;  // the rows read, in order

  double number(const ParamSpec& s) { return number(s, s.default_value); }
  double number(const ParamSpec& s, double default_value) {
    read.push_back(s.name);
    return numbers.count(s.name) ? numbers.at(s.name) : default_value;
  }
  int integer(const ParamSpec& s) {
    return static_cast<int>(number(s, static_cast<int>(s.default_value)));
  }
  bool boolean(const ParamSpec& s) { return number(s) != 0.0; }
  std::string text(const ParamSpec& s) {
    read.push_back(s.name);
    return texts.count(s.name) ? texts.at(s.name) : s.default_text;
  }
  std::string choice(const ParamSpec& s) { return text(s); }
};

const ParamTable& table() {
  static const ParamTable t = {
      choiceParam("mode", "realtime", "realtime|lockstep", "the pacing")
          .to(&Options::mode, {{"realtime", Mode::kRealtime}, {"lockstep", Mode::kLockstep}}),
      numberParam("rate", 1000.0, 1.0, 10000.0, "Hz", "the rate").to(&Options::rate_hz),
      numberParam("timeout", 0.02, 0.0, 1.0, "s", "the watchdog").to(&Options::timeout_us, 1e6),
      numberParam("timeout_ms", 0.02, 0.0, 1.0, "s", "the same in ms")
          .to(&Options::timeout_ms, 1e3),
      integerParam("count", 10, 0, 100, "how many").to(&Options::count),
      booleanParam("flag", true, "a switch").to(&Options::flag),
      textParam("frame", "world", "a frame").to(&Options::frame),
      choiceParam("stance", "inner", "inner|outer", "a word as it is").to(&Options::stance),
      numberParam("gain", 6.0, 0.0, 15.0, "N m/rad", "a field of a member (a function gives it)")
          .to<Options>([](auto& o) -> auto& { return o.inner.gain; }),
      choiceParam("inner_mode", "lockstep", "realtime|lockstep", "a nested enum")
          .to<Options>([](auto& o) -> auto& { return o.inner.mode; },
                       {{"realtime", Mode::kRealtime}, {"lockstep", Mode::kLockstep}}),
      integerParam("second_count", 3, 0, 10, "an element of an array, a function gives it too")
          .to<Options>([](auto& o) -> auto& { return o.inner.counts[1]; }),
      textParam("names", "a b", "a list").set<Options>([](const std::string& list, Options* o) {
        o->names.clear();
        std::string n;
        for (char c : list + " ") {
          if (c == ' ') {
            if (!n.empty()) o->names.push_back(n);
            n.clear();
          } else {
            n += c;
          }
        }
      }),
      numberParam("special", 1.0, 0.0, 10.0, "s", "defaults to rate / 1000 (a hook reads it)"),
  };
  return t;
}

ParamHooks specialHook(FakeChecker* p, Options* o) {
  return {{"special", [p, o](const ParamSpec& s) { o->special = p->number(s, o->rate_hz / 1e3); }}};
}

TEST(ParamTableBindings, TheDefaultsGoIntoTheirFields) {
  FakeChecker p;
  Options o;
  readTable(p, table(), &o, specialHook(&p, &o));
  EXPECT_EQ(o.mode, Mode::kRealtime);
  EXPECT_EQ(o.rate_hz, 1000.0);
  EXPECT_EQ(o.timeout_us, 20000U);
  EXPECT_DOUBLE_EQ(o.timeout_ms, 20.0);
  EXPECT_EQ(o.count, 10);
  EXPECT_TRUE(o.flag);
  EXPECT_EQ(o.frame, "world");
  EXPECT_EQ(o.stance, "inner");
  EXPECT_EQ(o.inner.gain, 6.0);
  EXPECT_EQ(o.inner.mode, Mode::kLockstep);
  EXPECT_EQ(o.inner.counts[0], -1);
  EXPECT_EQ(o.inner.counts[1], 3);
  EXPECT_EQ(o.names, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(o.special, 1.0);
}

TEST(ParamTableBindings, TheValuesGivenGoIntoTheirFieldsScaledAndAsEnums) {
  FakeChecker p;
  p.numbers = {{"rate", 250.0}, {"timeout", 0.0125}, {"timeout_ms", 0.5}, {"count", 7},
               {"flag", 0},     {"gain", 2.5},       {"special", 3.0},    {"second_count", 9}};
  p.texts = {{"mode", "lockstep"},
             {"frame", "odom"},
             {"stance", "outer"},
             {"names", " x,y  z "},
             {"inner_mode", "realtime"}};
  Options o;
  readTable(p, table(), &o, specialHook(&p, &o));
  EXPECT_EQ(o.mode, Mode::kLockstep);
  EXPECT_EQ(o.rate_hz, 250.0);
  EXPECT_EQ(o.timeout_us, 12500U);  // 0.0125 s, rounded to microseconds
  EXPECT_DOUBLE_EQ(o.timeout_ms, 500.0);
  EXPECT_EQ(o.count, 7);
  EXPECT_FALSE(o.flag);
  EXPECT_EQ(o.frame, "odom");
  EXPECT_EQ(o.stance, "outer");
  EXPECT_EQ(o.inner.gain, 2.5);
  EXPECT_EQ(o.inner.mode, Mode::kRealtime);
  EXPECT_EQ(o.inner.counts[1], 9);
  EXPECT_EQ(o.names, (std::vector<std::string>{"x,y", "z"}));
  EXPECT_EQ(o.special, 3.0);
}

TEST(ParamTableBindings, RowsAreReadInTheTablesOrderEachFollowedByItsHook) {
  FakeChecker p;
  Options o;
  std::vector<std::string> order;
  const ParamHooks special = specialHook(&p, &o);
  const ParamHooks hooks = {
      {"rate",  // a check, given the row
       [&](const ParamSpec& s) {
         order.push_back(std::string("after ") + s.name + ": " + std::to_string(o.rate_hz));
       }},
      {"flag", [&] { order.push_back("after flag"); }},  // a check of nothing
      {"special",
       [&](const ParamSpec& s) {
         special.at("special")(s);
         order.push_back("after special: " + std::to_string(o.special));
       }},
  };
  readTable(p, table(), &o, hooks);
  EXPECT_EQ(p.read, (std::vector<std::string>{"mode", "rate", "timeout", "timeout_ms", "count",
                                              "flag", "frame", "stance", "gain", "inner_mode",
                                              "second_count", "names", "special"}));
  EXPECT_EQ(order, (std::vector<std::string>{"after rate: 1000.000000", "after flag",
                                             "after special: 1.000000"}));
}

TEST(ParamTableBindings, AnUnboundRowWithoutAHookIsAProgrammingError) {
  FakeChecker p;
  Options o;
  EXPECT_THROW(readTable(p, table(), &o), std::logic_error);
  EXPECT_TRUE(p.read.empty());  // refused before anything is read
  ParamHooks typo = specialHook(&p, &o);
  typo.emplace("no_such_row", [] {});
  EXPECT_THROW(readTable(p, table(), &o, typo), std::logic_error);
}

TEST(ParamTableBindings, ARowBoundToAnotherStructIsNotRead) {
  struct Other {
    double rate_hz = 0.0;
  };
  const ParamTable t = {numberParam("rate", 1.0, 0.0, 2.0, "Hz", "r").to(&Other::rate_hz)};
  FakeChecker p;
  Options o;
  EXPECT_THROW(readTable(p, t, &o), std::logic_error);
  EXPECT_NE(checkBindings<Options>(t, {}), "");
  EXPECT_EQ(checkBindings<Other>(t, {}), "");
}

TEST(ParamTableBindings, AFieldOfAnotherTypeIsRefusedWhenTheTableIsBuilt) {
  EXPECT_THROW(numberParam("n", 1.0, 0.0, 2.0, "", "d").to(&Options::count), std::logic_error);
  EXPECT_THROW(integerParam("i", 1, 0, 2, "d").to(&Options::rate_hz), std::logic_error);
  EXPECT_THROW(booleanParam("b", true, "d").to(&Options::frame), std::logic_error);
  EXPECT_THROW(textParam("t", "", "d").to(&Options::flag), std::logic_error);
  EXPECT_THROW(integerParam("i", 1, 0, 2, "d").to(&Options::timeout_us, 1e6), std::logic_error);
  EXPECT_THROW(textParam("t", "", "d").set<Options>([](double, Options*) {}), std::logic_error);
  EXPECT_THROW(numberParam("n", 1.0, 0.0, 2.0, "", "d").set<Options>([](int, Options*) {}),
               std::logic_error);
  // A choice's words: each of the row's words once, no other.
  EXPECT_THROW(choiceParam("c", "realtime", "realtime|lockstep", "d")
                   .to(&Options::mode, {{"realtime", Mode::kRealtime}}),
               std::logic_error);
  EXPECT_THROW(choiceParam("c", "realtime", "realtime", "d")
                   .to(&Options::mode, {{"realtime", Mode::kRealtime}, {"fast", Mode::kLockstep}}),
               std::logic_error);
  EXPECT_THROW(textParam("t", "realtime", "d").to(&Options::mode, {{"realtime", Mode::kRealtime}}),
               std::logic_error);
  const auto an_int = [](auto& o) -> auto& { return o.inner.counts[0]; };
  EXPECT_THROW(numberParam("n", 1.0, 0.0, 2.0, "", "d").to<Options>(an_int), std::logic_error);
}

TEST(ParamTableBindings, CheckBindingsFindsARowNeitherBoundNorSpecial) {
  EXPECT_EQ(checkBindings<Options>(table(), {"special"}), "");
  EXPECT_EQ(checkBindings<Options>(table(), {}),
            "special: neither bound to a field of the node's options nor a special row\n");
  EXPECT_EQ(checkBindings<Options>(table(), {"special", "rate", "gone"}),
            "rate: a special row, yet bound\ngone: a special row that is not in the table\n");
}

TEST(ParamTableBindings, ABindingChangesNeitherTheDocsNorTheChecks) {
  ParamTable unbound;
  for (ParamSpec s : table()) {
    s.binding = nullptr;
    unbound.push_back(s);
  }
  EXPECT_EQ(walker_ros_utils::markdownTable(table()), walker_ros_utils::markdownTable(unbound));
  EXPECT_EQ(walker_ros_utils::checkParamTable(table()), "");
}

}  // namespace
