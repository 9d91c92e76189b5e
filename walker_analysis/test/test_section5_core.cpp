// walker_section5_core (Section 5 on the core alone) refusing bad step counts and numbers: one
// line naming the option, exit 2. It runs beside this test (devel or install space). And
// `walker_analysis section5`, the same search as a subcommand, finding what it finds.
#include <gtest/gtest.h>
#include <walker_ros_utils/param_table_checks.h>

#include <walker_ros_utils/temp_dir.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "walker_analysis/cli.h"
#include "walker_analysis/commands.h"
#include "walker_analysis/report.h"

namespace {

// walker_section5_core's --steps: the old tool took any count (atoi: "--steps 100000000" would
// have walked its 672 starts for years, "x" none at all); now a count whose run could pass the
// RK4-step cap, or one that is not an integer >= 1, is one line naming it and exit 2.
TEST(Section5Core, RefusesAStepCountPastItsCap) {
  const struct {
    const char *steps, *expected;
  } cases[] = {
      {"2000",
       "walker_section5_core: --steps 2000 x 672 starts x 3 s (a step's time limit) / 0.00025 s "
       "= 1.61e+10 RK4 steps: at most 1e+10 a run: use fewer --steps\n"},
      {"100000000",
       "walker_section5_core: --steps 100000000 x 672 starts x 3 s (a step's time limit) / "
       "0.00025 s = 8.06e+14 RK4 steps: at most 1e+10 a run: use fewer --steps\n"},
      {"x", "walker_section5_core: --steps: expected an integer >= 1, got 'x'\n"},
      {"0", "walker_section5_core: --steps: expected an integer >= 1, got '0'\n"},
  };
  for (const auto& c : cases) {
    std::string out;
    const int code = walker_ros_utils::runCapturing(
        walker_ros_utils::siblingExecutable("walker_section5_core"), {"--steps", c.steps}, &out);
    EXPECT_EQ(code, 2) << c.steps << ": " << out;
    EXPECT_EQ(out, c.expected);
  }
}

// Its numbers: atof read "nan", "inf", "0x10" and garbage ("fast" as 0); now decimal only within
// walker_analysis's and the controller's ranges, one line naming the option, exit 2.
TEST(Section5Core, RefusesHostileNumbersNamingTheOption) {
  const struct {
    std::vector<std::string> args;
    const char* expected;
  } cases[] = {
      {{"--k", "nan"},
       "walker_section5_core: --k: expected a decimal number (like 6, -0.5 or 2.5e-3), got "
       "'nan'\n"},
      {{"--k", "fast"},
       "walker_section5_core: --k: expected a decimal number (like 6, -0.5 or 2.5e-3), got "
       "'fast'\n"},
      {{"--slope-deg", "inf"},
       "walker_section5_core: --slope-deg: expected a decimal number (like 6, -0.5 or 2.5e-3), "
       "got 'inf'\n"},
      {{"--gear-ratio", "0x10"},
       "walker_section5_core: --gear-ratio: expected a decimal number (like 6, -0.5 or 2.5e-3), "
       "got '0x10'\n"},
      {{"--heel-factor", "1e999"},
       "walker_section5_core: --heel-factor: 1e999 is out of range [1e-06, 1]\n"},
      {{"--rotor-inertia", "-1"},
       "walker_section5_core: --rotor-inertia: -1 is out of range [0, 0.1]\n"},
      // Every parameter of the model registry is an option, with the registry's range.
      {{"--hip-damping", "nan"},
       "walker_section5_core: --hip-damping: expected a decimal number (like 6, -0.5 or 2.5e-3), "
       "got 'nan'\n"},
      {{"--outer-shank-mass", "1e9"},
       "walker_section5_core: --outer-shank-mass: 1e9 is out of range [0.001, 1000]\n"},
      {{"--restitution", "2"},
       "walker_section5_core: --restitution: 2 is out of range [1e-06, 1]\n"},
      {{"--k"},
       "walker_section5_core: --k: expected a decimal number (like 6, -0.5 or 2.5e-3), got ''\n"},
      {{"--knee-locked-below", "0.03"},
       "walker_section5_core: --knee-locked-below 0.03 must be below --knee-free-above (0.02 "
       "rad)\n"},
      {{"--controller", "ideel"},
       "walker_section5_core: --controller: expected hardware or ideal, got 'ideel'\n"},
  };
  for (const auto& c : cases) {
    std::string out;
    const int code = walker_ros_utils::runCapturing(
        walker_ros_utils::siblingExecutable("walker_section5_core"), c.args, &out);
    EXPECT_EQ(code, 2) << c.args[0] << ": " << out;
    EXPECT_EQ(out, c.expected);
  }
}

// A URDF it cannot read (missing, or not a walker): one line naming --urdf, exit 2 (an uncaught
// exception aborted it before).
TEST(Section5Core, RefusesAUrdfItCannotReadNamingTheOption) {
  const walker_ros_utils::TempDir dir("section5_urdf");
  const std::string not_a_walker = dir.file("x.urdf");
  {
    std::ofstream f(not_a_walker);
    f << "<robot name=\"x\"><link name=\"a\"/></robot>";
  }
  for (const std::string& urdf : {std::string("no_such_walker.urdf"), not_a_walker}) {
    std::string out;
    const int code = walker_ros_utils::runCapturing(
        walker_ros_utils::siblingExecutable("walker_section5_core"), {"--urdf", urdf}, &out);
    EXPECT_EQ(code, 2) << urdf << ": " << out;
    EXPECT_EQ(out.rfind("walker_section5_core: --urdf " + urdf + ": ", 0), 0u) << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  }
}

// The subcommand walks the same starts as walker_section5_core, to its printed digits.
TEST(Section5Command, FindsTheStartsWalkerSection5CoreFinds) {
  using walker_sim::analysis::Value;
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"--k", "3", "--steps", "20"}, {"--k", "3", "--controller", "ideal"}}) {
    std::string out;
    ASSERT_EQ(walker_ros_utils::runCapturing(
                  walker_ros_utils::siblingExecutable("walker_section5_core"), args, &out),
              0)
        << out;
    walker_sim::analysis::Report r = walker_sim::analysis::runCommand("section5", args).report;
    std::ostringstream lines;
    for (const std::vector<Value>& row : r.tables.front().rows) {
      char line[200];
      std::snprintf(line, sizeof line,
                    "  step0 %.2f m, ratio %4.1f, stance %s: %d steps; period %.3f s, step %.3f m, "
                    "speed %.3f m/s\n",
                    row[0].asNumber(), row[1].asNumber(), row[2].asString().c_str(),
                    static_cast<int>(row[3].asNumber()), row[6].asNumber(), row[7].asNumber(),
                    row[8].asNumber());
      lines << line;
    }
    char count[100];
    std::snprintf(count, sizeof count, "%d of 672 starts walk",
                  static_cast<int>(r.summary["walking_starts"].asNumber()));
    ASSERT_EQ(r.tables.front().name, "walking");
    EXPECT_NE(out.find(lines.str()), std::string::npos) << out << "\n---\n" << lines.str();
    EXPECT_NE(out.find(count), std::string::npos) << out;
    EXPECT_GT(r.tables.front().rows.size(), 0u) << args[1];
    EXPECT_EQ(r.table("starts").rows.size(), 672u);
  }
}

// Its refusals name the option, as walker_section5_core's do.
TEST(Section5Command, RefusesWhatWalkerSection5CoreRefuses) {
  const struct {
    std::vector<std::string> args;
    const char* expected;
  } cases[] = {
      {{"--steps", "2000"},
       "--steps 2000 x 672 starts x 3 s (a step's time limit) / 0.00025 s = 1.61e+10 RK4 steps: "
       "at most 1e+10 a run: use fewer --steps"},
      {{"--knee-locked-below", "0.03"},
       "--knee-locked-below 0.03 must be below --knee-free-above (0.02 rad)"},
      {{"--controller", "ideel"}, "--controller"},
      {{"--theta3", "true"}, "--theta3"},
  };
  for (const auto& c : cases) {
    try {
      walker_sim::analysis::runCommand("section5", c.args);
      ADD_FAILURE() << c.args[0] << " accepted";
    } catch (const walker_sim::analysis::UsageError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos) << e.what();
    }
  }
}

}  // namespace
