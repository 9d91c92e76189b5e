// Every subcommand's --json output parsed back, the report renderers, and the option errors.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "walker_sim/analysis/cli.h"
#include "walker_sim/analysis/commands.h"
#include "walker_sim/analysis/parallel.h"
#include "walker_sim/analysis/report.h"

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
  const Value& m = v["floquet_multipliers"];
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
#endif
