// Every subcommand's --json output parsed back, the report renderers, and the option errors.
#include <gtest/gtest.h>
#include <walker_ros_utils/temp_dir.h>

#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "walker_analysis/cli.h"
#include "walker_analysis/commands.h"
#include "walker_analysis/model_options.h"
#include "walker_analysis/parallel.h"
#include "walker_analysis/report.h"

using namespace walker_sim::analysis;

namespace {
Value runJson(const std::string& command, std::vector<std::string> args) {
  args.push_back("--json");
  const CommandOutput out = runCommand(command, args);
  EXPECT_EQ(out.format, Format::kJson);
  return parseJson(render(out.report, out.format));
}

void expectNumber(const Value& v, const std::string& key) {
  ASSERT_TRUE(v.has(key)) << key;
  EXPECT_TRUE(v[key].isNumber()) << key;
}
}  // namespace

TEST(Commands, SwingLinearJsonHasTheIssueKeys) {
  const Value v = runJson("swing-linear", {});
  for (const char* key : {"k_critical_positive", "k_critical_negative", "frequency_hz_positive",
                          "frequency_hz_negative", "mode_ratio_magnitude", "mode_ratio_phase_deg"})
    expectNumber(v, key);
  ASSERT_TRUE(v["undamped_unstable_range"].isArray());
  ASSERT_EQ(v["undamped_unstable_range"].size(), 2u);
  EXPECT_NEAR(v["k_critical_positive"].asNumber(), 1.427, 5e-4);
  EXPECT_NEAR(v["frequency_hz_negative"].asNumber(), 0.611, 5e-4);
  EXPECT_NEAR(v["undamped_unstable_range"][0].asNumber(), 6.32, 0.01);
  EXPECT_TRUE(v["growth"].isArray());
  EXPECT_GT(v["growth"].size(), 100u);
}

// The model block names every joint parameter of both legs and the hip, as set (the summary
// showed only the inner knee's damping and offset, and called the uniform model "gamma3 = 0.15"
// whatever --gamma said).
TEST(Commands, TheModelBlockShowsEveryJointParameterOfBothLegs) {
  const Value v = runJson("limit-cycle", {"--model", "robot", "--hip-damping", "0.05",
                                          "--outer-knee-damping", "0.2"})["model"];
  EXPECT_DOUBLE_EQ(v["hip_damping_nms"].asNumber(), 0.05);
  EXPECT_DOUBLE_EQ(v["outer_knee_damping_nms"].asNumber(), 0.2);
  for (const char* key :
       {"inner_knee_damping_nms", "inner_knee_offset_deg", "outer_knee_offset_deg",
        "hip_friction_nm", "hip_friction_rate_scale_radps", "rotor_inertia_kgm2", "gear_ratio"})
    expectNumber(v, key);
  const Value u = runJson("limit-cycle", {"--gamma", "0.3"})["model"];
  EXPECT_EQ(u["name"].asString().find("gamma3"), std::string::npos) << u["name"].asString();
  EXPECT_DOUBLE_EQ(u["inner_knee_damping_nms"].asNumber(), 0.3);
  EXPECT_DOUBLE_EQ(u["outer_knee_damping_nms"].asNumber(), 0.3);
}

// The model block gives each leg's thigh and shank length as the URDF reader read them (what
// walker_bag_report's stick figure draws): walker.urdf's links are 0.4 m, its stoppers 2 deg.
TEST(Commands, TheModelBlockShowsBothLegsLinkLengths) {
  const Value v = runJson("limit-cycle", {"--model", "robot"})["model"];
  for (const char* side : {"inner", "outer"}) {
    const std::string leg(side);
    EXPECT_DOUBLE_EQ(v[leg + "_thigh_length_m"].asNumber(), 0.4) << leg;
    EXPECT_DOUBLE_EQ(v[leg + "_shank_length_m"].asNumber(), 0.4) << leg;
    EXPECT_NEAR(v[leg + "_knee_offset_deg"].asNumber(), 2.0, 1e-8) << leg;  // -0.034906585 rad
  }
  const Value u =
      runJson("limit-cycle", {"--leg-length", "1.2", "--shank-length-ratio", "0.25"})["model"];
  EXPECT_DOUBLE_EQ(u["inner_thigh_length_m"].asNumber(), 0.9);
  EXPECT_DOUBLE_EQ(u["outer_shank_length_m"].asNumber(), 0.3);
}

// `model`: the model block alone, the same block limit-cycle reports for the same options, and no
// gait (no key of a limit cycle); a bad model option is refused as in any command.
TEST(Commands, ModelPrintsTheModelBlockAlone) {
  const std::vector<std::string> options = {
      "--model", "robot", "--hip-damping", "0.05", "--outer-knee-offset-deg", "1.5", "--k", "4"};
  const Value v = runJson("model", options);
  ASSERT_TRUE(v.isObject());
  // The model block and the provenance every JSON output carries (test_provenance.cpp).
  ASSERT_EQ(v.asObject().size(), 2u) << toJson(v, 2);
  EXPECT_EQ(v.asObject()[0].first, "model");
  EXPECT_EQ(v.asObject()[1].first, "provenance");
  EXPECT_EQ(toJson(v["model"], 2), toJson(runJson("limit-cycle", options)["model"], 2));
  EXPECT_DOUBLE_EQ(v["model"]["k"].asNumber(), 4.0);
  EXPECT_DOUBLE_EQ(v["model"]["outer_knee_offset_deg"].asNumber(), 1.5);
  EXPECT_DOUBLE_EQ(v["model"]["inner_thigh_length_m"].asNumber(), 0.4);
  const Value u = runJson("model", {"--leg-length", "1.2", "--shank-length-ratio", "0.25"});
  EXPECT_DOUBLE_EQ(u["model"]["outer_thigh_length_m"].asNumber(), 0.9);
  EXPECT_DOUBLE_EQ(u["model"]["inner_shank_length_m"].asNumber(), 0.3);
  EXPECT_THROW(runCommand("model", {"--restitution", "1.5"}), std::invalid_argument);
  EXPECT_THROW(runCommand("model", {"--urdf", "/nonexistent.urdf"}), std::invalid_argument);
  EXPECT_THROW(runCommand("model", {"--method", "fd"}), UsageError);  // limit-cycle's, not its
}

TEST(Commands, SwingSimJson) {
  const Value v = runJson("swing-sim", {"--case", "fig4"});
  EXPECT_GT(v["fig4"]["knee_strikes"].asNumber(), 4);
  EXPECT_TRUE(v["fig4"]["last_cycle_before_8_5_s"]["valid"].asBool());
  EXPECT_GT(v["history"].size(), 1000u);
  const Value s = runJson("swing-sim", {"--case", "small", "--small-duration", "60"});
  EXPECT_NEAR(s["small"]["k"].asNumber(), 1.6, 1e-12);
  EXPECT_NEAR(s["small"]["last_20_s"]["theta3_lag_deg"].asNumber(),
              s["small"]["linear_mode_ratio_phase_deg"].asNumber(), 1.0);
}

TEST(Commands, LimitCycleJsonHasTheIssueKeys) {
  const Value v = runJson("limit-cycle", {"--method", "both"});
  EXPECT_TRUE(v["found"].asBool());
  EXPECT_TRUE(v["stable"].asBool());
  for (const char* key : {"period_s", "step_length_m", "velocity_mps", "power_paper_w",
                          "power_mechanical_w", "efficiency_paper", "min_clearance_m"})
    expectNumber(v, key);
  const Value& m = v["floquet_multipliers_abs"];
  ASSERT_EQ(m.size(), 4u);
  for (size_t i = 1; i < m.size(); ++i) EXPECT_GE(m[i - 1].asNumber(), m[i].asNumber());
  ASSERT_EQ(v["fixed_point"]["theta"].size(), 3u);
  ASSERT_EQ(v["fixed_point"]["omega"].size(), 3u);
  EXPECT_GT(v["fixed_point"]["theta"][0].asNumber(), 3.0);  // theta1 = pi - theta0
  EXPECT_LT(v["multiplier_max_difference"].asNumber(), 1e-5);
  EXPECT_NEAR(v["efficiency_paper"].asNumber(),
              v["velocity_mps"].asNumber() / v["power_paper_w"].asNumber(), 1e-9);
}

TEST(Commands, KRangeJson) {
  const Value v = runJson("k-range", {"--k-coarse-step", "0.5", "--k-resolution", "0.05"});
  EXPECT_TRUE(v["found"].asBool());
  EXPECT_LT(v["k_low"].asNumber(), 6.0);
  EXPECT_GT(v["k_high"].asNumber(), 6.0);
  EXPECT_TRUE(v["upper"]["how"].isString());
}

TEST(Commands, SweepJsonAndCsv) {
  const Value v = runJson("sweep", {"--param", "k", "--from", "5.5", "--to", "7.5", "--step", "0.5",
                                    "--threads", "2", "--no-progress"});
  ASSERT_EQ(v["points"].size(), 5u);
  EXPECT_TRUE(v["points"][0]["stable"].asBool());
  EXPECT_FALSE(v["points"][4]["stable"].asBool());
  EXPECT_EQ(v["points"][4]["stability"].asString(), "flip (period doubling)");
  ASSERT_EQ(v["transitions"].size(), 1u);
  const Value l = runJson(
      "sweep", {"--param", "shank-length-ratio", "--from", "0.5", "--to", "0.55", "--step", "0.05",
                "--k-coarse-step", "0.5", "--k-resolution", "0.1", "--no-progress"});
  ASSERT_EQ(l["points"].size(), 2u);
  EXPECT_TRUE(l["points"][0]["found"].asBool());
  EXPECT_NEAR(l["points"][0]["k"].asNumber(),
              0.5 * (l["points"][0]["k_low"].asNumber() + l["points"][0]["k_high"].asNumber()),
              1e-9);
  // CSV: a header and one line per point; --no-header drops the header (to append shards).
  CommandOutput csv = runCommand("sweep", {"--param", "k", "--from", "6", "--to", "6.5", "--step",
                                           "0.5", "--csv", "--no-progress"});
  const std::string text = render(csv.report, csv.format, csv.csv_header);
  EXPECT_EQ(text.compare(0, 8, "index,k,"), 0);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3);
  csv = runCommand("sweep", {"--param", "k", "--from", "6", "--to", "6.5", "--step", "0.5", "--csv",
                             "--no-header", "--no-progress", "--shard", "1/2"});
  const std::string part = render(csv.report, csv.format, csv.csv_header);
  EXPECT_EQ(part.compare(0, 2, "1,"), 0);
  EXPECT_EQ(std::count(part.begin(), part.end(), '\n'), 1);
}

TEST(Commands, BifurcationJson) {
  const Value v = runJson("bifurcation", {"--from", "6", "--to", "7.5", "--step", "1.5",
                                          "--transient", "150", "--record", "4", "--no-progress"});
  ASSERT_EQ(v["per_k"].size(), 2u);
  EXPECT_EQ(v["per_k"][0]["distinct_step_lengths"].asNumber(), 1);
  EXPECT_EQ(v["per_k"][1]["distinct_step_lengths"].asNumber(), 2);  // period 2 at k = 7.5
  EXPECT_EQ(v["orbit"].size(), 8u);
}

TEST(Commands, KneeTorqueJson) {
  const Value v = runJson("knee-torque", {"--sample-period", "0.005"});
  ASSERT_EQ(v["per_offset"].size(), 2u);
  // Fig. 7: without offset the stance knee unloads briefly after heel strike; with 2 deg it never
  // does.
  const Value& zero = v["per_offset"][0]["on_offset_free_gait"];
  const Value& two = v["per_offset"][1]["on_offset_free_gait"];
  EXPECT_GT(zero["stance_knee_torque_max_nm"].asNumber(), 0.0);
  EXPECT_GT(zero["stance_knee_unloaded_s"].asNumber(), 0.0);
  EXPECT_LT(zero["stance_knee_unloaded_s"].asNumber(), 0.1);
  EXPECT_LT(two["stance_knee_torque_max_nm"].asNumber(), 0.0);
  EXPECT_LT(two["swing_knee_torque_max_phase2_nm"].asNumber(), 0.0);
}

TEST(Commands, ClearanceBasinTimestepSimulateJson) {
  const Value c = runJson("clearance", {"--values", "6"});
  EXPECT_NEAR(c["per_value"][0]["min_clearance_m"].asNumber(), 0.0056, 3e-4);
  EXPECT_GT(c["clearance"].size(), 100u);
  const Value b = runJson(
      "basin", {"--length-count", "3", "--rate-count", "2", "--no-paper-line", "--no-progress"});
  EXPECT_EQ(b["cells"].size(), 6u);
  EXPECT_TRUE(b["gait_found"].asBool());
  const Value t = runJson("timestep", {"--transient", "2", "--steps", "4"});
  ASSERT_EQ(t["schemes"].size(), 6u);
  EXPECT_LT(std::abs(t["schemes"][1]["period_error_s"].asNumber()),
            1e-6);  // RK4 0.25 ms, exact events
  const Value s = runJson("simulate", {"--steps", "2", "--sample-period", "0.01"});
  EXPECT_EQ(s["steps"].size(), 2u);
  EXPECT_EQ(s["outcome"].asString(), "walking");
  EXPECT_GT(s["samples"].size(), 50u);
}

TEST(Commands, OptionErrorsNameTheOption) {
  auto message = [](const std::string& cmd, const std::vector<std::string>& args) {
    try {
      runCommand(cmd, args);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("limit-cycle", {"--k", "abc"}).find("--k"), std::string::npos);
  EXPECT_NE(message("limit-cycle", {"--model", "moon"}).find("--model"), std::string::npos);
  EXPECT_NE(message("limit-cycle", {"--restitution", "1.5"}).find("--restitution"),
            std::string::npos);
  EXPECT_NE(message("limit-cycle", {"--theta3", "maybe"}).find("--theta3"), std::string::npos);
  EXPECT_NE(message("limit-cycle", {"--gamma", "-1"}).find("--gamma"), std::string::npos);
  EXPECT_NE(message("limit-cycle", {"--urdf", "/nonexistent.urdf"}).find("--urdf"),
            std::string::npos);
  EXPECT_NE(message("limit-cycle", {"--kk", "6"}).find("unknown option --kk"), std::string::npos);
  EXPECT_NE(message("sweep",
                    {"--param", "k", "--from", "3", "--to", "4", "--step", "1", "--shard", "2/2"})
                .find("--shard"),
            std::string::npos);
  EXPECT_NE(message("sweep", {"--param", "mass", "--from", "3", "--to", "4", "--step", "1"})
                .find("--param"),
            std::string::npos);
  EXPECT_NE(message("sweep", {"--param", "leg-length", "--from", "-1", "--to", "4", "--step", "1"})
                .find("leg length"),
            std::string::npos);
  EXPECT_NE(message("frobnicate", {}).find("unknown command"), std::string::npos);
  const CommandOutput help = runCommand("basin", {"--help"});
  EXPECT_TRUE(help.help);
  EXPECT_NE(help.help_text.find("--shard"), std::string::npos);
}

TEST(Commands, EveryCommandHasHelp) {
  for (const CommandInfo& c : commands()) {
    const CommandOutput out = runCommand(c.name, {"--help"});
    EXPECT_TRUE(out.help) << c.name;
    if (c.name != "merge")  // merge reads outputs: no model
      EXPECT_NE(out.help_text.find("--model"), std::string::npos) << c.name;
    EXPECT_NE(out.help_text.find("--json"), std::string::npos) << c.name;
  }
}

TEST(Report, RenderersShareOneStructure) {
  Report r;
  r.summary.set("a", 1.5);
  r.summary.set("missing", std::nan(""));
  r.summary.set("list", Value::numbers({1.0, 2.0}));
  Value nested = Value::object();
  nested.set("x", "text, with comma");
  r.summary.set("nested", nested);
  Table t("rows", {"i", "name"});
  t.add({0, "zero"});
  t.add({1, "one"});
  r.tables.push_back(t);
  const Value j = parseJson(renderJson(r));
  EXPECT_DOUBLE_EQ(j["a"].asNumber(), 1.5);
  EXPECT_TRUE(j["missing"].isNull());  // JSON has no NaN
  EXPECT_EQ(j["rows"][1]["name"].asString(), "one");
  EXPECT_EQ(j["nested"]["x"].asString(), "text, with comma");
  const std::string flat = renderCsv(r);
  EXPECT_EQ(flat.substr(0, flat.find('\n')), "a,missing,list.0,list.1,nested.x");
  EXPECT_NE(flat.find("\"text, with comma\""), std::string::npos);
  r.csv_table = "rows";
  EXPECT_EQ(renderCsv(r), "i,name\n0,zero\n1,one\n");
  EXPECT_NE(renderText(r).find("rows (2 rows)"), std::string::npos);
  EXPECT_THROW(parseJson("{\"a\": }"), JsonError);
  EXPECT_THROW(parseJson("[1, 2"), JsonError);
}

TEST(Parallel, ShardsCoverTheGridOnce) {
  EXPECT_THROW(parseShard("2/2"), std::invalid_argument);
  EXPECT_THROW(parseShard("a/2"), std::invalid_argument);
  EXPECT_THROW(parseShard("1"), std::invalid_argument);
  for (size_t n : {1u, 7u, 101u}) {
    size_t covered = 0, expected_begin = 0;
    for (size_t i = 0; i < 4; ++i) {
      const Shard s = parseShard(std::to_string(i) + "/4");
      EXPECT_EQ(s.begin(n), expected_begin);
      covered += s.end(n) - s.begin(n);
      expected_begin = s.end(n);
    }
    EXPECT_EQ(covered, n);
  }
  std::vector<int> hits(1000, 0);
  parallelFor(hits.size(), 4, [&](size_t i, size_t) { hits[i]++; });
  for (int h : hits) ASSERT_EQ(h, 1);
}

#ifdef WALKER_ANALYSIS_EXE
TEST(Executable, PrintsJsonAndExitsTwoOnBadOptions) {
  FILE* pipe = popen(WALKER_ANALYSIS_EXE " limit-cycle --json 2>/dev/null", "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof(buffer), pipe)) out.append(buffer, n);
  EXPECT_EQ(WEXITSTATUS(pclose(pipe)), 0);
  EXPECT_TRUE(parseJson(out)["found"].asBool());
  const int status = std::system(WALKER_ANALYSIS_EXE " limit-cycle --k nine >/dev/null 2>&1");
  EXPECT_EQ(WEXITSTATUS(status), 2);
}

namespace {
class TempDir : public walker_ros_utils::TempDir {
 public:
  TempDir() : walker_ros_utils::TempDir("walker_analysis_test") {}
};

struct ToolRun {
  int exit_code = -1;  // 128 + the signal when it died of one
  std::string out, err;
};

// PROGRAM ARGS (a shell command line), its stdout and stderr.
ToolRun runProgram(const std::string& program, const std::string& args) {
  TempDir dir;
  const std::string err_path = dir.file("stderr");
  FILE* pipe = popen((program + " " + args + " 2>" + err_path).c_str(), "r");
  ToolRun r;
  if (!pipe) return r;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof(buffer), pipe)) r.out.append(buffer, n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream err(err_path);
  std::stringstream text;
  text << err.rdbuf();
  r.err = text.str();
  return r;
}

// walker_analysis ARGS.
ToolRun runTool(const std::string& args) { return runProgram(WALKER_ANALYSIS_EXE, args); }

std::string nestedUrdf(int depth) {
  std::string s = "<robot name=\"w\">";
  for (int i = 0; i < depth; ++i) s += "<a>";
  for (int i = 0; i < depth; ++i) s += "</a>";
  return s + "</robot>";
}
}  // namespace

// Each refused with one line naming the file and what is wrong, exit 2, and with --json one JSON
// object on stdout. The old tool died of SIGSEGV on the deep file (urdfdom's parser overflowed
// the stack) and read /dev/zero forever, its memory growing.
TEST(Executable, RefusesDeepEndlessAndLargeUrdfFiles) {
  TempDir dir;
  const std::string deep = dir.file("deep.urdf");
  {
    std::ofstream f(deep);
    f << nestedUrdf(100000);
  }
  ToolRun r = runTool("limit-cycle --urdf " + deep + " --json");
  const std::string what =
      "--urdf " + deep + ": XML nested 100001 deep (at most 64 allowed; level 65 at line 1)";
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err, "walker_analysis limit-cycle: " + what + "\n");
  const Value error = parseJson(r.out);
  EXPECT_EQ(error["error"].asString(), what);
  EXPECT_EQ(error["exit_code"].asNumber(), 2);

  r = runTool("limit-cycle --urdf /dev/zero");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err,
            "walker_analysis limit-cycle: --urdf /dev/zero: not a regular file (a character "
            "device)\n");
  EXPECT_EQ(r.out, "");
  r = runTool("basin --urdf /tmp");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "walker_analysis basin: --urdf /tmp: not a regular file (a directory)\n");
  const std::string big = dir.file("big.urdf");
  {
    std::ofstream f(big);
    f << "<robot name=\"w\"><!--" << std::string(2 << 20, ' ') << "--></robot>";
  }
  r = runTool("limit-cycle --urdf " + big);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "walker_analysis limit-cycle: --urdf " + big +
                       ": larger than 1048576 bytes (at most 1048576 allowed)\n");
}

// Hostile numbers in a URDF: exit 2 and one line naming the file, the link (or joint), the value
// and the allowed range. The old tool said "reset: state has non-finite entries" (exit 1) of a
// thigh of 1e200 m, found no gait (exit 0) with an inertia of 1e300 or a stopper at -0.49 rad, and
// said "mass must be > 0, got 0" of a mass of nan or 1e999.
TEST(Executable, RefusesAUrdfWithHostileNumbersNamingTheLinkAndTheValue) {
  std::string uniform;
  {
    std::ifstream f(findDescriptionUrdf("walker_uniform.urdf"));
    std::stringstream text;
    text << f.rdbuf();
    uniform = text.str();
  }
  ASSERT_GT(uniform.size(), 1000u);
  // The uniform URDF with the first `from` after `anchor` replaced by `to`.
  const auto edited = [&uniform](const std::string& anchor, const std::string& from,
                                 const std::string& to) {
    std::string xml = uniform;
    const size_t at = xml.find(from, xml.find(anchor));
    EXPECT_NE(at, std::string::npos) << from;
    return xml.replace(at, from.size(), to);
  };
  const std::string thigh = "<link name=\"inner_thigh\">", knee = "<joint name=\"inner_knee\"";
  const std::string mass = "<mass value=\"2.0\"/>";
  const struct {
    std::string name, urdf, expected;
  } cases[] = {
      {"inertia", edited(thigh, "ixx=\"0.0266666667\"", "ixx=\"1e300\""),
       "link 'inner_thigh': inertia ixx 1e+300 kg m^2 is out of range: allowed [-100000, 100000] "
       "kg m^2"},
      {"thigh", edited(knee, "xyz=\"0 0 -0.40\"", "xyz=\"0 0 -1e200\""),
       "link 'inner_thigh': length 1e+200 m is out of range: allowed [0.0001, 10] m (from its "
       "origin to its distal joint)"},
      {"mass_huge", edited(thigh, mass, "<mass value=\"1e300\"/>"),
       "link 'inner_thigh': mass 1e+300 kg is out of range: allowed [0.001, 1000] kg"},
      {"mass_tiny", edited(thigh, mass, "<mass value=\"1e-300\"/>"),
       "link 'inner_thigh': mass 1e-300 kg is out of range: allowed [0.001, 1000] kg"},
      {"mass_nan", edited(thigh, mass, "<mass value=\"nan\"/>"),
       "link 'inner_thigh': <mass value=\"nan\">: 'nan' is not a decimal number (line 171)"},
      {"mass_1e999", edited(thigh, mass, "<mass value=\"1e999\"/>"),
       "link 'inner_thigh': <mass value=\"1e999\">: 1e999 is beyond the range of a double (at most "
       "1.8e308 in magnitude) (line 171)"},
      {"rpy", edited(thigh, "rpy=\"0 0 0\"", "rpy=\"0 1e300 0\""),
       "link 'inner_thigh': <origin rpy=\"0 1e300 0\">: 1e300 rad is out of range: allowed "
       "[-6.28319, 6.28319] rad (one turn either way) (line 170)"},
      {"stopper", edited(knee, "lower=\"0\"", "lower=\"-0.49\""),
       "joint 'inner_knee': <limit lower> (the knee stopper, -phi_off) -0.49 rad is out of range: "
       "allowed [-0.349066, 0.349066] rad"},
  };
  TempDir dir;
  for (const auto& c : cases) {
    const std::string path = dir.file(c.name + ".urdf");
    {
      std::ofstream f(path);
      f << c.urdf;
    }
    for (const char* command : {"limit-cycle", "simulate"}) {
      const ToolRun r = runTool(std::string(command) + " --urdf " + path);
      EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.err;
      EXPECT_EQ(r.out, "") << c.name;
      EXPECT_EQ(r.err, "walker_analysis " + std::string(command) + ": --urdf " + path + ": " +
                           c.expected + "\n");
    }
  }
}

// 10^5 x 10^5 cells would need ~24 TB: refused before anything is computed (the old tool found
// the gait, then died of bad_alloc, exit 1).
TEST(Executable, BasinRefusesAGridThatDoesNotFitInMemory) {
  const ToolRun r = runTool("basin --length-count 100000 --rate-count 100000 --json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err,
            "walker_analysis basin: --length-count 100000 x --rate-count 100000 gives 10000000000 "
            "rows, at most 1000000 a run (each stays in memory until printed): use fewer points or "
            "split the grid with --shard i/n, n >= 10000\n");
  EXPECT_EQ(parseJson(r.out)["exit_code"].asNumber(), 2);
  EXPECT_THROW(runCommand("basin", {"--length-count", "2000", "--rate-count", "1000"}), UsageError);
  EXPECT_THROW(
      runCommand("bifurcation", {"--from", "3", "--to", "9", "--step", "0.0001", "--record", "20"}),
      UsageError);  // 60001 values x 20 recorded steps
  EXPECT_THROW(runCommand("simulate", {"--duration", "1000", "--sample-period", "1e-5"}),
               UsageError);
  EXPECT_THROW(runCommand("swing-sim", {"--duration", "1e5", "--sample-period", "1e-4"}),
               UsageError);
  // The rows of one table are capped whatever the command: no bad_alloc.
  Table t("t", {"x"});
  t.rows.resize(kMaxTableRows);
  EXPECT_THROW(t.add({1}), std::length_error);
}

// Work of unbounded length: each of these was accepted and would have run for hours to days (10^12
// RK4 steps, 4 10^6 limit-cycle solves, 10^9 basin steps); now refused before anything is
// computed, exit 2, one line naming the options whose product is too large and the cap.
TEST(Executable, RefusesRunsWhoseWorkExceedsItsCap) {
  std::string seeds = "7";  // 200 values
  for (int i = 0; i < 199; ++i) seeds += ",7";
  const std::string values = seeds + "," + seeds + "," + seeds + "," + seeds + "," + seeds + ",7";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"simulate --duration 1e6 --integrator rk4 --dt 1e-6 --sample-period 10",
       "simulate: --duration 1e6 / --dt 1e-06 = 1e+12 RK4 steps: at most 1e+10 a run: use a "
       "larger --dt or a shorter --duration"},
      {"simulate --duration 1e6 --integrator rk4 --dt 1e-6",
       "simulate: --duration 1e6 / --dt 1e-06 = 1e+12 RK4 steps: at most 1e+10"},
      {"simulate --steps 1000000 --integrator paper --dt 1e-4",
       "simulate: --steps 1000000 x 5 s (a step's time limit) / --dt 0.0001 = 5e+10 RK4 steps: "
       "at most 1e+10 a run"},
      {"k-range --k-min -200 --k-max 200 --k-coarse-step 1e-4",
       "k-range: (--k-max 200 - --k-min -200) / --k-coarse-step 1e-4 = 4e+06 limit-cycle solves: "
       "at most 1e+06 a run: use a larger --k-coarse-step or a narrower --k-min..--k-max"},
      {"sweep --param shank-mass-ratio --from 0.05 --to 0.8 --step 2e-5",
       "sweep: 37501 values of --param (--from, --to, --step) x (--k-max 30 - --k-min 0) / "
       "--k-coarse-step 0.25 = 4.5e+06 limit-cycle solves: at most 1e+06 a run"},
      {"sweep --param leg-length --from 0.5 --to 1.8 --step 0.001 --k-coarse-step 0.01",
       "sweep: 1301 values of --param (--from, --to, --step) x (--k-max 30 - --k-min 0) / "
       "--k-coarse-step 0.01 = 3.9e+06 limit-cycle solves: at most 1e+06 a run"},
      {"bifurcation --step 0.0001 --transient 100000 --record 1",
       "bifurcation: 60001 values of k (--from, --to, --step) x (--transient 100000 + --record 1) "
       "= 6e+09 steps: at most 1e+08 a run: use a larger --step, fewer steps or --shard i/n"},
      {"bifurcation --integrator rk4 --dt 1e-6",
       "bifurcation: 121 values of k (--from, --to, --step) x (--transient 100 + --record 16) x "
       "5 s (a step's time limit) / --dt 1e-06 = 7.03e+10 RK4 steps: at most 1e+10 a run"},
      {"basin --length-count 1000 --rate-count 1000 --max-steps 1000",
       "basin: 1000000 cells (--length-count x --rate-count) x --max-steps 1000 = 1e+09 steps: "
       "at most 1e+08 a run: use fewer points or --max-steps, or split the grid with --shard "
       "i/n, n >= 10"},
      {"timestep --transient 100000 --steps 100000",
       "timestep: (--transient 100000 + --steps 100000) x 5 s (a step's time limit) x 13000 "
       "steps/s (the fixed-step schemes) = 1.3e+10 RK4 steps: at most 1e+10 a run"},
      {"fit --free hip-damping=0:0.2,gamma=0:0.3,hip-friction=0:0.1,rotor-inertia=0:1e-3,"
       "knee-offset-deg=0:1 --target period=1.3 --refine 100 --max-iterations 1000",
       "fit: --samples 256 + (--refine 100 x (--max-iterations 1000 + 1) + 1) x (2 x 5 free + 1) = "
       "1.1e+06 limit-cycle solves: at most 1e+06 a run: use fewer --samples, --refine or "
       "--max-iterations"},
      {"limit-cycle --seed-omega-ratio " + seeds,
       "limit-cycle: --seed-step-length (7 values) x --seed-omega-ratio (200 values) = 1400 seed "
       "starts: at most 1000 a run: give fewer seeds"},
      {"knee-torque --offsets-deg " + values,
       "knee-torque: --offsets-deg: 1001 values, at most 1000"},
      {"clearance --values " + values, "clearance: --values: 1001 values, at most 1000"},
  };
  for (const auto& [args, expected] : cases) {
    const ToolRun r = runTool(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(r.out, "") << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_EQ(r.err.rfind("walker_analysis " + expected, 0), 0u)
        << args.substr(0, 200) << ":\n"
        << r.err << "expected it to start with:\nwalker_analysis " << expected;
  }
}

// Option values are decimal: strtod read "0x10" as 16 and "1e3x" as an error only by luck.
TEST(Commands, NumbersAreDecimalOnly) {
  auto message = [](const std::string& cmd, const std::vector<std::string>& args) {
    try {
      runCommand(cmd, args);
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  for (const char* bad : {"0x10", "0X10", "0x1p3", "1e3x", "nan", "NAN", "inf", "-inf", "infinity",
                          "", " 6", "6 ", "6,5", "e3", ".", "1e", "--6"})
    EXPECT_EQ(
        message("swing-linear", {"--k", bad}),
        std::string("--k: expected a decimal number (like 6, -0.5 or 2.5e-3), got '") + bad + "'")
        << bad;
  EXPECT_EQ(message("swing-linear", {"--k", "1e400"}), "--k: 1e400 is out of range [-200, 200]");
  for (const char* good : {"6", "+6", "6.", "0.6e1", ".6e1", "-6E0", "60e-1"})
    EXPECT_EQ(message("swing-linear", {"--k", good}), "accepted") << good;
  for (const char* bad : {"0x10", "1e3", "16.0", "+", "9999999999999999999999"})
    EXPECT_NE(message("basin", {"--length-count", bad}).find("--length-count"), std::string::npos)
        << bad;
  EXPECT_EQ(message("basin", {"--length-count", "1e3"}),
            "--length-count: expected a decimal integer (like 50), got '1e3'");
  EXPECT_EQ(message("limit-cycle", {"--seed-step-length", "0.2,0x1"}),
            "--seed-step-length: expected comma-separated decimal numbers, got '0.2,0x1'");
  EXPECT_EQ(message("limit-cycle", {"--seed-step-length", "0.2,"}),
            "--seed-step-length: expected comma-separated decimal numbers, got '0.2,'");
  EXPECT_THROW(parseShard("0x1/4"), std::invalid_argument);
  EXPECT_THROW(parseShard(" 1/4"), std::invalid_argument);
  EXPECT_THROW(parseShard("1/+4x"), std::invalid_argument);
}

// `walker_analysis model` as walker_bag_report runs it: --urdf FILE --json, one object, exit 0;
// a URDF it refuses: exit 2, one line naming the file, the error object.
TEST(Executable, ModelReadsAUrdfAndPrintsItsBlock) {
  const std::string urdf = findDescriptionUrdf("walker.urdf");
  ASSERT_FALSE(urdf.empty());
  ToolRun r = runTool("model --urdf " + urdf + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const Value v = parseJson(r.out);
  EXPECT_NEAR(v["model"]["inner_knee_offset_deg"].asNumber(), 2.0, 1e-8);
  EXPECT_DOUBLE_EQ(v["model"]["outer_shank_length_m"].asNumber(), 0.4);
  r = runTool("model --urdf /nonexistent.urdf --json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "walker_analysis model: --urdf /nonexistent.urdf: No such file or directory\n");
  EXPECT_EQ(parseJson(r.out)["command"].asString(), "model");
  r = runTool("model");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("outer_thigh_length_m"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("period_s"), std::string::npos) << r.out;
}

// --json: one JSON object on stdout whatever fails (the old tool printed nothing there).
TEST(Executable, JsonErrorObjectOnFailure) {
  ToolRun r = runTool("limit-cycle --k nine --json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err,
            "walker_analysis limit-cycle: --k: expected a decimal number (like 6, -0.5 or 2.5e-3), "
            "got 'nine'\n");
  Value v = parseJson(r.out);
  EXPECT_EQ(v["error"].asString(),
            "--k: expected a decimal number (like 6, -0.5 or 2.5e-3), got 'nine'");
  EXPECT_EQ(v["exit_code"].asNumber(), 2);
  EXPECT_EQ(v["command"].asString(), "limit-cycle");
  r = runTool("limit-cycle --json --kk 6");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(parseJson(r.out)["error"].asString(), "unknown option --kk (did you mean --k?)");
  r = runTool("limit-cycle --json --csv");
  EXPECT_EQ(parseJson(r.out)["error"].asString(), "--json and --csv exclude each other");
  // A failure while computing: exit 1, the same object.
  r = runTool("simulate --from-limit-cycle --k 0 --json");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  v = parseJson(r.out);
  EXPECT_EQ(v["exit_code"].asNumber(), 1);
  EXPECT_EQ(v["error"].asString().rfind("--from-limit-cycle: no limit cycle found", 0), 0u)
      << v["error"].asString();
  EXPECT_EQ(r.err, "walker_analysis simulate: error: " + v["error"].asString() + "\n");
  // Without --json, stdout stays empty.
  EXPECT_EQ(runTool("limit-cycle --k nine").out, "");
}

// fit's bad input: each refused before anything is computed, exit 2, one line naming the option
// and the bad part, nothing on stdout.
TEST(Executable, FitRefusesBadParametersAndTargets) {
  const std::string ok_free = " --free hip-damping=0:0.2";
  const std::string ok_target = " --target period=1.3";
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"fit --free no-such=0:1" + ok_target, {"--free", "unknown parameter 'no-such'"}},
      {"fit --free hip-damping=0.5:0.1" + ok_target, {"--free", "hip-damping", "min 0.5"}},
      {"fit --free hip-damping=0:x" + ok_target, {"--free hip-damping", "'x' is not a number"}},
      {"fit" + ok_free + " --target period=fast", {"--target period", "'fast' is not a number"}},
      {"fit" + ok_free + " --target speed=1", {"--target", "unknown figure 'speed'"}},
      {"fit" + ok_free + " --target period=-1", {"--target", "period must be > 0"}},
      {"fit" + ok_target, {"--free is required"}},
      {"fit --free rotor-inertia=-1:0.01" + ok_target, {"--free", "rotor-inertia"}},
  };
  for (const auto& [args, words] : cases) {
    const ToolRun r = runTool(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(r.out, "") << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_EQ(r.err.rfind("walker_analysis fit: --", 0), 0u) << args << ": " << r.err;
    for (const std::string& w : words) EXPECT_NE(r.err.find(w), std::string::npos) << r.err;
  }
  const ToolRun r = runTool("fit --free no-such=0:1" + ok_target + " --json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(parseJson(r.out)["command"].asString(), "fit");
}

// The joint-dissipation and rotor options (issue 11's physics) and hostile values of fit's inputs:
// NaN, inf, out of range, empty, huge; each exit 2 with one line naming the option, nothing on
// stdout.
TEST(Executable, RefusesHostileValuesOfThePhysicsAndFitOptions) {
  const std::string fit = "fit --free hip-damping=0:0.2 --target period=1.3";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"limit-cycle --rotor-inertia nan", "--rotor-inertia"},
      {"limit-cycle --gear-ratio inf", "--gear-ratio"},
      {"limit-cycle --hip-friction -1", "--hip-friction: -1 is out of range"},
      {"limit-cycle --hip-friction-rate-scale 0", "--hip-friction-rate-scale: 0 is out of range"},
      {"limit-cycle --hip-damping 1e300", "--hip-damping"},
      {"limit-cycle --inner-knee-damping nan", "--inner-knee-damping"},
      {"limit-cycle --outer-knee-offset-deg 1e300", "--outer-knee-offset-deg"},
      {"fit --free hip-damping=0:0.2 --target period=nan",
       "--target period: 'nan' is not a number"},
      {"fit --free hip-damping=0:0.2 --target period=", "--target period: '' is not a number"},
      {"fit --free hip-damping=0:inf --target period=1.3", "--free hip-damping: 'inf'"},
      {"fit --free hip-damping=nan:1 --target period=1.3", "--free hip-damping: 'nan'"},
      {fit + " --target-sigma nan", "--target-sigma"},
      {fit + " --samples 1000000000000", "--samples: 1000000000000 is out of range"},
      {"limit-cycle --support-leg-inertia nan", "--support-leg-inertia"},
      {"limit-cycle --support-leg-inertia -1", "--support-leg-inertia: -1 is out of range"},
      {"limit-cycle --support-leg-inertia 1e300", "--support-leg-inertia: 1e300 is out of range"},
      // --continue-from reads its values as the options do (it took strtod's nan, inf and hex).
      {"limit-cycle --continue-from k=nan", "--continue-from k: expected a decimal number"},
      {"limit-cycle --continue-from k=inf", "--continue-from k: expected a decimal number"},
      {"limit-cycle --continue-from gamma=0x10", "--continue-from gamma: expected a decimal"},
      {"limit-cycle --continue-from k=", "--continue-from k: expected a decimal number"},
      {"limit-cycle --continue-from k=1e999", "--continue-from k: 1e999 is out of range"},
      {"limit-cycle --continue-from k=500", "--continue-from k: 500 is out of range [-200, 200]"},
      {"limit-cycle --continue-from restitution=0", "--continue-from restitution: 0 is out of"},
      {"limit-cycle --continue-from slope-deg=-90", "--continue-from slope-deg: -90 is out of"},
      {"limit-cycle --continue-from mass=1", "--continue-from: mass cannot be continued"},
      {"fit --free k=nan% --target period=1.3", "--free k: 'nan' is not a number"},
      {"fit --free k=1e400% --target period=1.3", "--free k: '1e400' is not a number"},
      {"fit --free k=-1000% --target period=1.3", "--free: k=-1000%: P% is the box"},
      {"fit --free k=inf%:+10% --target period=1.3", "--free k: 'inf' is not a number"},
      {"fit --free k=10% --bag /nonexistent.bag --angle-sigma-deg nan", "--angle-sigma-deg"},
      {"fit --free k=10% --bag /nonexistent.bag --time-sigma inf", "--time-sigma"},
      {"fit --free k=10% --bag /nonexistent.bag --phase-points 1", "--phase-points: 1 is out"},
      {"fit --free k=10% --bag /nonexistent.bag --skip-steps -1", "--skip-steps: -1 is out"},
      {"fit --free k=10% --bag /nonexistent.bag --skip-steps 1e9", "--skip-steps"},
  };
  for (const auto& [args, words] : cases) {
    const ToolRun r = runTool(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(r.out, "") << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << args << ": " << r.err;
  }
}
// walker_analysis itself loads neither Ceres nor rosbag (nor what they bring: glog, SuiteSparse,
// BLAS): only `fit` needs them, and it runs walker_analysis_fit. ldd lists every shared library
// the loader maps at start-up.
TEST(Executable, LoadsNoCeresAndNoRosbagAtStartUp) {
  const ToolRun r = runTool("--help");
  EXPECT_EQ(r.exit_code, 0);
  FILE* pipe = popen("ldd " WALKER_ANALYSIS_EXE, "r");
  ASSERT_NE(pipe, nullptr);
  std::string libraries;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof(buffer), pipe)) libraries.append(buffer, n);
  ASSERT_EQ(WEXITSTATUS(pclose(pipe)), 0);
  ASSERT_NE(libraries.find("libwalker_analysis_studies"), std::string::npos) << libraries;
  for (const char* name : {"ceres", "glog", "suitesparse", "cholmod", "blas", "rosbag", "roscpp"})
    EXPECT_EQ(libraries.find(name), std::string::npos) << name << " in:\n" << libraries;
}

// ... and hands `fit` over to walker_analysis_fit: fit's options, its refusals and its exit codes.
TEST(Executable, HandsFitToItsSibling) {
  const ToolRun help = runTool("fit --help");
  EXPECT_EQ(help.exit_code, 0) << help.err;
  EXPECT_NE(help.out.find("--free"), std::string::npos) << help.out;
  const ToolRun bad = runTool("fit --free no-such=0:1 --target period=1.3");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err.rfind("walker_analysis fit: ", 0), 0u) << bad.err;
}

// ... and when the sibling is not there (walker_analysis copied alone, a partial install) or is
// not a program: one line naming the file and what to do, exit 1, with --json the error object,
// whatever fit's options (--help too: they are the sibling's). Its other commands still run.
TEST(Executable, FitWithoutItsSiblingNamesTheMissingProgram) {
  TempDir dir;
  const std::string copy = dir.file("walker_analysis");
  std::filesystem::copy_file(WALKER_ANALYSIS_EXE, copy);
  std::filesystem::permissions(copy, std::filesystem::perms::owner_all);
  const std::string fit = dir.file("walker_analysis_fit");
  const std::string advice =
      ": walker_analysis fit runs that program, which belongs beside walker_analysis: rebuild "
      "or reinstall walker_analysis";
  const std::string missing = "cannot run " + fit + " (No such file or directory)" + advice;
  for (const char* args :
       {"fit --free hip-damping=0:0.2 --target period=1.3", "fit --help", "fit"}) {
    const ToolRun r = runProgram(copy, args);
    EXPECT_EQ(r.exit_code, 1) << args << ": " << r.err;
    EXPECT_EQ(r.err, "walker_analysis fit: error: " + missing + "\n") << args;
    EXPECT_EQ(r.out, "") << args;
  }
  const ToolRun json = runProgram(copy, "fit --free hip-damping=0:0.2 --json");
  EXPECT_EQ(json.exit_code, 1) << json.err;
  const Value v = parseJson(json.out);
  EXPECT_EQ(v["error"].asString(), missing);
  EXPECT_EQ(v["exit_code"].asNumber(), 1);
  EXPECT_EQ(v["command"].asString(), "fit");
  // A file of that name that is no program (root too needs an execute bit).
  std::ofstream(fit) << "not a program\n";
  const ToolRun not_a_program = runProgram(copy, "fit --help");
  EXPECT_EQ(not_a_program.exit_code, 1);
  EXPECT_EQ(not_a_program.err, "walker_analysis fit: error: cannot run " + fit +
                                   " (Permission denied)" + advice + "\n");
  const ToolRun help = runProgram(copy, "--help");
  EXPECT_EQ(help.exit_code, 0) << help.err;
  EXPECT_NE(help.out.find("limit-cycle"), std::string::npos) << help.out;
}

#ifdef WALKER_ANALYSIS_STARTUP_BENCH_EXE
// walker_analysis_startup_bench's --runs: atoi took "x" as 0 (then the usage line) and "5x",
// "0x10", "1e3" as 5, 0, 1; now it is read as walker_analysis reads an integer, and anything but a
// decimal integer in 1..100000 is one line naming --runs, exit 2, nothing on stdout.
TEST(StartupBench, RunsIsADecimalIntegerInItsRange) {
  const std::string bad_integer =
      "walker_analysis_startup_bench: --runs: expected a decimal "
      "integer (like 50), got ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--runs x", bad_integer + "'x'"},
      {"--runs 5x", bad_integer + "'5x'"},
      {"--runs 0x10", bad_integer + "'0x10'"},
      {"--runs 1e3", bad_integer + "'1e3'"},
      {"--runs 2.5", bad_integer + "'2.5'"},
      {"--runs ''", bad_integer + "''"},
      {"--runs ' 5'", bad_integer + "' 5'"},
      {"--runs 0", "walker_analysis_startup_bench: --runs: 0 is out of range [1, 100000]"},
      {"--runs -3", "walker_analysis_startup_bench: --runs: -3 is out of range [1, 100000]"},
      {"--runs 100001",
       "walker_analysis_startup_bench: --runs: 100001 is out of range [1, 100000]"},
      {"--runs 99999999999999999999",
       "walker_analysis_startup_bench: --runs: "
       "99999999999999999999 is out of range [1, 100000]"},
      {"--runs", "walker_analysis_startup_bench: --runs needs a value (N in 1..100000)"},
      {"--runs 2 --runs 3", "walker_analysis_startup_bench: --runs given twice"},
      {"--run 5",
       "walker_analysis_startup_bench: unexpected argument '--run' (usage: "
       "walker_analysis_startup_bench [--runs N])"},
  };
  for (const auto& [args, line] : cases) {
    const ToolRun r = runProgram(WALKER_ANALYSIS_STARTUP_BENCH_EXE, args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(r.err, line + "\n") << args;
    EXPECT_EQ(r.out, "") << args;
  }
  // A good count is taken as given (each of the five cases run once: a few tens of ms).
  const ToolRun one = runProgram(WALKER_ANALYSIS_STARTUP_BENCH_EXE, "--runs 1");
  EXPECT_EQ(one.exit_code, 0) << one.err;
  EXPECT_NE(one.out.find(", 1 runs each in turn,"), std::string::npos) << one.out;
}
#endif
#endif
