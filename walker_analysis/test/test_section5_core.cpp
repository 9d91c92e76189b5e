// walker_section5_core (Section 5 on the core alone) refusing bad step counts and numbers: one
// line naming the option, exit 2. It runs beside this test (devel or install space).
#include <gtest/gtest.h>
#include <walker_ros_utils/param_table_checks.h>

#include <string>
#include <vector>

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

}  // namespace
