// The outputs' provenance and version, the SHA-256 that hashes the URDFs, the JSON numbers'
// round trip, the signed multipliers beside their moduli, --model identified, and `merge` of
// sharded sweeps.
#include <gtest/gtest.h>
#include <walker_ros_utils/temp_dir.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "walker_analysis/cli.h"
#include "walker_analysis/commands.h"
#include "walker_analysis/model_options.h"
#include "walker_analysis/provenance.h"
#include "walker_analysis/report.h"
#include "walker_analysis/sha256.h"

using namespace walker_sim::analysis;

namespace {
Value runJson(const std::string& command, std::vector<std::string> args) {
  args.push_back("--json");
  const CommandOutput out = runCommand(command, args);
  return parseJson(render(out.report, out.format));
}

std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// A command line's stdout and exit status.
std::string run(const std::string& command, int* status) {
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  if (!pipe) return out;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof(buffer), pipe)) out.append(buffer, n);
  const int s = pclose(pipe);
  *status = WIFEXITED(s) ? WEXITSTATUS(s) : 128;
  return out;
}
}  // namespace

// FIPS 180-2, appendix B (SHA-256): one block, two blocks, a million 'a'; and the empty string.
TEST(Sha256, FipsVectors) {
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  // 55, 56 and 64 bytes: the padding's one- and two-block edges.
  EXPECT_EQ(sha256Hex(std::string(55, 'a')),
            "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318");
  EXPECT_EQ(sha256Hex(std::string(56, 'a')),
            "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a");
  EXPECT_EQ(sha256Hex(std::string(64, 'a')),
            "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb");
}

TEST(Provenance, EveryJsonOutputCarriesIt) {
  const Value v = runJson("limit-cycle", {"--k", "6"});
  const Value& p = v["provenance"];
  EXPECT_EQ(p["program"].asString(), "walker_analysis");
  EXPECT_EQ(p["version"].asString(), packageVersion());
  EXPECT_FALSE(p["git_commit"].asString().empty());
  ASSERT_EQ(p["command_line"].size(), 5u);
  EXPECT_EQ(p["command_line"][1].asString(), "limit-cycle");
  EXPECT_EQ(p["command_line"][3].asString(), "6");
  EXPECT_EQ(p["command_line"][4].asString(), "--json");
  EXPECT_EQ(p["model"].asString(), "built-in table (no URDF read)");
  EXPECT_EQ(p["urdfs"].size(), 0u);
  // Not in the table nor the CSV.
  const CommandOutput text = runCommand("model", {});
  EXPECT_EQ(render(text.report, Format::kText).find("provenance"), std::string::npos);
  EXPECT_EQ(render(text.report, Format::kCsv).find("provenance"), std::string::npos);
}

TEST(Provenance, NamesTheUrdfReadAndItsHash) {
  const std::string path = findDescriptionUrdf("walker.urdf");
  ASSERT_FALSE(path.empty());
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--model", "robot"}, std::vector<std::string>{"--urdf", path}}) {
    const Value p = runJson("model", args)["provenance"];
    EXPECT_EQ(p["model"].asString(), "URDF");
    ASSERT_EQ(p["urdfs"].size(), 1u);
    EXPECT_EQ(p["urdfs"][0]["path"].asString(), path);
    EXPECT_EQ(p["urdfs"][0]["sha256"].asString(), sha256Hex(fileBytes(path)));
  }
  // The next run of the same process reads none.
  EXPECT_EQ(runJson("model", {})["provenance"]["urdfs"].size(), 0u);
}

// nlohmann-json writes the shortest text that reads back to the same double.
TEST(Provenance, AFixedPointRoundTripsBitForBit) {
  const CommandOutput out = runCommand("limit-cycle", {"--json"});
  const Value& written = out.report.summary["fixed_point"];
  const Value read = parseJson(render(out.report, Format::kJson))["fixed_point"];
  for (const char* key : {"theta", "omega"})
    for (size_t i = 0; i < 3; ++i) {
      const double a = written[key][i].asNumber(), b = read[key][i].asNumber();
      EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << key << i;
    }
  for (double x : {0.1, 1.0 / 3.0, -2.2250738585072014e-308, 4.9e-324, 1.7976931348623157e308,
                   3.0728, 9007199254740993.0}) {
    const double y = parseJson(toJson(Value(x))).asNumber();
    EXPECT_EQ(std::memcmp(&x, &y, sizeof x), 0) << x;
  }
}

// floquet_multipliers signed (docs/reproduction.md: 0.744, -0.680, -0.197, 0), the moduli in
// floquet_multipliers_abs; a complex pair null in the signed list.
TEST(Multipliers, SignedBesideTheirModuli) {
  const Value v = runJson("limit-cycle", {"--method", "both"});
  const Value& m = v["floquet_multipliers"];
  const Value& a = v["floquet_multipliers_abs"];
  ASSERT_EQ(m.size(), 4u);
  EXPECT_NEAR(m[0].asNumber(), 0.744, 5e-4);
  EXPECT_NEAR(m[1].asNumber(), -0.680, 5e-4);
  EXPECT_NEAR(m[2].asNumber(), -0.197, 5e-4);
  for (size_t i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(a[i].asNumber(), std::abs(m[i].asNumber()));
  EXPECT_NEAR(v["floquet_multipliers_variational"][1].asNumber(), -0.680, 5e-4);
  // k = 4.5: a stable gait with a complex pair (the k sweep's rows below k = 5.25).
  const Value c = runJson("limit-cycle", {"--k", "4.5"});
  size_t pairs = 0;
  for (size_t i = 0; i < 4; ++i)
    if (c["floquet_multipliers_complex"][i][1].asNumber() != 0.0) {
      ++pairs;
      EXPECT_TRUE(c["floquet_multipliers"][i].isNull());
      EXPECT_GT(c["floquet_multipliers_abs"][i].asNumber(), 0.0);
    }
  EXPECT_EQ(pairs, 2u);
  const Value s = runJson("sweep", {"--param", "k", "--from", "6", "--to", "6", "--step", "1"});
  EXPECT_NEAR(s["points"][0]["multiplier_2"].asNumber(), -0.680, 5e-4);
  EXPECT_NEAR(s["points"][0]["multiplier_2_abs"].asNumber(), 0.680, 5e-4);
}

TEST(Model, IdentifiedIsWalkerIdentifiedUrdf) {
  const Value v = runJson("model", {"--model", "identified"});
  EXPECT_NE(v["model"]["name"].asString().find("walker_identified.urdf"), std::string::npos);
  EXPECT_EQ(v["model"]["k"].asNumber(), 3.0);  // the robot's default, as for --model robot
  const std::string path = findDescriptionUrdf("walker_identified.urdf");
  EXPECT_EQ(v["provenance"]["urdfs"][0]["sha256"].asString(), sha256Hex(fileBytes(path)));
  const Value u = runJson("model", {"--urdf", path});
  EXPECT_EQ(toJson(u["model"]["parameters"]), toJson(v["model"]["parameters"]));
  EXPECT_THROW(runCommand("model", {"--model", "identifed"}), UsageError);
}

// A 3-shard sweep merged: the unsharded rows, in order; the shard that holds the model's k
// continues from the same point as the unsharded run (bit for bit), the others from their own
// seeds (the solver's tolerance).
TEST(Merge, ThreeShardsOfASweepAreTheUnshardedSweep) {
  walker_ros_utils::TempDir dir("walker_analysis_merge");
  const std::vector<std::string> sweep{"--param", "k",      "--from", "4",         "--to",
                                       "7",       "--step", "0.25",   "--threads", "1"};
  auto shardRun = [&](const std::string& shard) {
    std::vector<std::string> args = sweep;
    args.insert(args.end(), {"--shard", shard, "--json"});
    const CommandOutput out = runCommand("sweep", args);
    return render(out.report, Format::kJson);
  };
  std::vector<std::string> files;
  for (int i = 2; i >= 0; --i) {  // any order
    files.push_back(dir.file("part-" + std::to_string(i) + ".json"));
    write(files.back(), shardRun(std::to_string(i) + "/3"));
  }
  std::vector<std::string> whole_args = sweep;
  whole_args.push_back("--json");
  const CommandOutput whole_out = runCommand("sweep", whole_args);
  const Value whole = parseJson(render(whole_out.report, Format::kJson));
  std::vector<std::string> merge_args = files;
  merge_args.push_back("--json");
  const CommandOutput merged_out = runCommand("merge", merge_args);
  const Value merged = parseJson(render(merged_out.report, Format::kJson));

  const Value& a = whole["points"];
  const Value& b = merged["points"];
  ASSERT_EQ(a.size(), 13u);
  ASSERT_EQ(b.size(), 13u);
  size_t identical = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(b[i]["index"].asNumber(), static_cast<double>(i));
    if (toJson(a[i]) == toJson(b[i])) ++identical;
    for (const char* key : {"k", "period_s", "step_length_m", "velocity_mps", "power_paper_w",
                            "min_clearance_m", "theta1", "omega1", "multiplier_1_abs"}) {
      const double x = a[i][key].asNumber(), y = b[i][key].asNumber();
      EXPECT_LE(std::abs(x - y), 1e-6 * std::abs(x)) << key << " row " << i;
    }
    EXPECT_EQ(a[i]["stability"].asString(), b[i]["stability"].asString());
  }
  // Shard 2/3 (k = 6..7) starts at k = 6 as the whole run does: its 5 rows bit for bit.
  for (size_t i = 8; i < 13; ++i) EXPECT_EQ(toJson(a[i]), toJson(b[i])) << "row " << i;
  EXPECT_GE(identical, 5u);
  EXPECT_EQ(toJson(whole["stable_intervals"]), toJson(merged["stable_intervals"]));
  EXPECT_EQ(toJson(whole["transitions"]), toJson(merged["transitions"]));
  EXPECT_EQ(merged["points"].size(), whole["points"].size());
  EXPECT_EQ(merged["shard"].asString(), "0/1");
  EXPECT_EQ(merged["merged_shards"].asNumber(), 3.0);
  EXPECT_EQ(merged["merged_from"].size(), 3u);
  EXPECT_EQ(merged["provenance"]["command_line"][1].asString(), "merge");
  // The CSV of the merge is the unsharded CSV's layout; a row of shard 2 the same text.
  const std::string csv = render(merged_out.report, Format::kCsv);
  const std::string whole_csv = render(whole_out.report, Format::kCsv);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), whole_csv.substr(0, whole_csv.find('\n')));
  EXPECT_EQ(csv.substr(csv.rfind('\n', csv.size() - 2)),
            whole_csv.substr(whole_csv.rfind('\n', whole_csv.size() - 2)));

  // Refused, naming the file: a shard twice, a missing shard, a shard of another run.
  const auto refusal = [&](const std::vector<std::string>& args) {
    try {
      runCommand("merge", args);
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal({files[0], files[0], files[1], files[2]}).find("given twice"),
            std::string::npos);
  EXPECT_NE(refusal({files[0], files[1]}).find("missing shard 0 of 3"), std::string::npos);
  std::vector<std::string> other = sweep;
  other[7] = "0.5";
  other.insert(other.end(), {"--shard", "1/3", "--json"});
  const std::string foreign = dir.file("foreign.json");
  write(foreign, render(runCommand("sweep", other).report, Format::kJson));
  EXPECT_NE(refusal({files[0], foreign, files[2]}).find("not a shard of the run of"),
            std::string::npos);
  write(dir.file("bad.json"), "{");
  EXPECT_NE(refusal({dir.file("bad.json")}).find("bad.json: not the JSON"), std::string::npos);
  EXPECT_NE(refusal({dir.file("none.json")}).find("cannot be read"), std::string::npos);
  EXPECT_NE(refusal({}).find("give the --json outputs"), std::string::npos);
}

#ifdef WALKER_ANALYSIS_EXE
TEST(Executable, VersionIsOneLine) {
  for (const std::string& program :
       {std::string(WALKER_ANALYSIS_EXE), std::string(WALKER_ANALYSIS_EXE) + "_fit"}) {
    int status = -1;
    const std::string out = run(program + " --version", &status);
    EXPECT_EQ(status, 0) << program;
    const std::string name = program.substr(program.rfind('/') + 1);
    EXPECT_EQ(out, versionLine(name) + "\n");
    EXPECT_EQ(out.rfind(name + " 0.", 0), 0u) << out;
  }
  int status = -1;
  run(std::string(WALKER_ANALYSIS_EXE) + " --version extra 2>/dev/null", &status);
  EXPECT_EQ(status, 2);
  // The command line as run, argv[0] too.
  const std::string json = run(std::string(WALKER_ANALYSIS_EXE) + " model --json", &status);
  EXPECT_EQ(status, 0);
  const Value argv = parseJson(json)["provenance"]["command_line"];
  EXPECT_EQ(argv[0].asString(), WALKER_ANALYSIS_EXE);
  EXPECT_EQ(argv[1].asString(), "model");
  // The error object too.
  const Value error = parseJson(
      run(std::string(WALKER_ANALYSIS_EXE) + " model --k nine --json 2>/dev/null", &status));
  EXPECT_EQ(status, 2);
  EXPECT_EQ(error["provenance"]["command_line"][3].asString(), "nine");
  EXPECT_EQ(error["provenance"]["version"].asString(), packageVersion());
}

#ifdef WALKER_REPO_DIR
// The scripts' --version: walker_analysis's version and commit under their own name, one line.
TEST(Executable, TheScriptsPrintTheirVersion) {
  for (const std::string script : {"walker_plots", "walker_bag_report"}) {
    int status = -1;
    const std::string out = run("WALKER_ANALYSIS=" WALKER_ANALYSIS_EXE
                                " /usr/bin/python3 " WALKER_REPO_DIR "/walker_analysis/scripts/" +
                                    script + " --version",
                                &status);
    EXPECT_EQ(status, 0) << script;
    EXPECT_EQ(out, versionLine(script) + "\n");
  }
}
#endif
#endif

// A basin's cells are independent runs: its shards merged are the unsharded basin bit for bit
// (the counts recomputed from the merged cells).
TEST(Merge, TwoShardsOfABasinAreTheUnshardedBasinBitForBit) {
  walker_ros_utils::TempDir dir("walker_analysis_merge");
  const std::vector<std::string> basin{"--length-count", "4",  "--rate-count", "3",
                                       "--max-steps",    "20", "--threads",    "1"};
  std::vector<std::string> files;
  for (const char* shard : {"1/2", "0/2"}) {
    std::vector<std::string> args = basin;
    args.insert(args.end(), {"--shard", shard, "--json"});
    files.push_back(dir.file(std::string("basin-") + shard[0] + ".json"));
    write(files.back(), render(runCommand("basin", args).report, Format::kJson));
  }
  std::vector<std::string> args = basin;
  args.push_back("--json");
  const Value whole = parseJson(render(runCommand("basin", args).report, Format::kJson));
  files.push_back("--json");
  const Value merged = parseJson(render(runCommand("merge", files).report, Format::kJson));
  for (const auto& kv : whole.asObject())
    if (kv.first != "elapsed_s" && kv.first != "provenance")
      EXPECT_EQ(toJson(kv.second), toJson(merged[kv.first])) << kv.first;
  EXPECT_EQ(merged["cells"].size(), 12u);  // the table (JSON puts it over the summary's count)
}
