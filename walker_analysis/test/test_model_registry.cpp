// The registry of model parameters (model_registry.h) and its consumers in walker_analysis: every
// row is an option (with its range and aliases), a fit parameter, a --continue-from name and a key
// of the JSON model block, with no per-row code in any of them; docs/model.md holds its table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "walker_analysis/cli.h"
#include "walker_analysis/commands.h"
#include "walker_analysis/fit.h"
#include "walker_analysis/model_options.h"
#include "walker_analysis/report.h"
#include "walker_sim/model_registry.h"
// The option tables of walker_analysis (addModelOptions, modelSpec): private to its sources.
#include "../src/commands/command_parts.h"

using namespace walker_sim;
using namespace walker_sim::analysis;

namespace {
Value modelBlock(std::vector<std::string> args) {
  args.push_back("--json");
  const CommandOutput out = runCommand("limit-cycle", args);
  return parseJson(render(out.report, out.format))["model"];
}

std::string usageError(const std::vector<std::string>& args) {
  try {
    runCommand("limit-cycle", args);
  } catch (const UsageError& e) {
    return e.what();
  } catch (const std::invalid_argument& e) {
    return std::string("invalid_argument, not a usage error: ") + e.what();
  }
  return "no error";
}

// A value of the row's inside its range that differs from the uniform model's (a link's 99 %).
double changed(const ModelParameter& r, const GaitModel& base) {
  const double v = r.get(base);
  return v != 0.0 ? 0.99 * v : 0.01 * r.max;
}

std::string text(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}
}  // namespace

TEST(ModelRegistry, NamesAreUniqueAcrossNamesAndAliases) {
  std::vector<std::string> names;
  for (const ModelParameter& r : modelParameters()) {
    names.push_back(r.name);
    for (const std::string& a : r.aliases) names.push_back(a);
    EXPECT_LE(r.min, r.max) << r.name;
    EXPECT_FALSE(r.meaning.empty()) << r.name;
    EXPECT_TRUE(r.get && r.set) << r.name;
  }
  for (size_t i = 0; i < names.size(); ++i)
    for (size_t j = 0; j < i; ++j) EXPECT_NE(names[i], names[j]);
  EXPECT_EQ(findModelParameter("gamma"), findModelParameter("knee_damping"));
  EXPECT_EQ(findModelParameter("restitution"), findModelParameter("heel-strike-velocity-factor"));
  EXPECT_EQ(findModelParameter("heel_factor"), findModelParameter("heel_strike_velocity_factor"));
  EXPECT_EQ(findModelParameter("no_such"), nullptr);
}

// --model uniform is Table 1 as paperUniform() states it; walker_uniform.urdf holds the same to
// its printed digits (10: the bars' inertias 0.0266666667 and 0.0133333333, 1.25e-9 relative).
TEST(ModelRegistry, TheUniformUrdfIsTable1ToItsPrintedDigits) {
  const WalkerParameters table1 = buildModel(ModelSpec()).parameters;
  ModelSpec from_urdf;
  from_urdf.urdf_path = findDescriptionUrdf("walker_uniform.urdf");
  ASSERT_FALSE(from_urdf.urdf_path.empty());
  const WalkerParameters urdf = buildModel(from_urdf).parameters;
  ModelValues a, b;
  a.parameters = urdf;
  b.parameters = table1;
  for (const ModelParameter& r : modelParameters()) {
    if (r.group == ParameterGroup::kController) continue;
    EXPECT_NEAR(r.get(a), r.get(b), 2e-9 * std::max(1.0, std::abs(r.get(b)))) << r.name;
  }
  EXPECT_EQ(urdf.gravity_mps2, table1.gravity_mps2);
}

TEST(ModelRegistry, EveryRowIsAnOptionWithItsRangeAndAliases) {
  const std::string help = runCommand("limit-cycle", {"--help"}).help_text;
  const GaitModel base = buildModel(ModelSpec());
  for (const ModelParameter& r : modelParameters()) {
    const std::string option = "--" + ModelParameter::optionName(r.name);
    EXPECT_NE(help.find(option + " "), std::string::npos) << option;
    EXPECT_NE(help.find(r.rangeText()), std::string::npos) << option;
    for (const std::string& a : r.aliases)
      EXPECT_NE(help.find("--" + ModelParameter::optionName(a) + " "), std::string::npos) << a;
    // Set through the option parser: the model has it.
    OptionParser p("walker_analysis", "limit-cycle", "");
    command::addModelOptions(p);
    const double v = changed(r, base);
    p.parse({option, text(v)});
    const GaitModel m = buildModel(command::modelSpec(p));
    EXPECT_DOUBLE_EQ(r.get(m), v) << option;
  }
}

TEST(ModelRegistry, EveryRowRefusesHostileValuesNamingTheOption) {
  for (const ModelParameter& r : modelParameters()) {
    const std::string option = "--" + ModelParameter::optionName(r.name);
    for (const std::string& bad :
         {std::string("nan"), std::string("inf"), std::string(""), std::string("0x10"),
          std::string("1e999"), text(2 * r.max + 1), text(r.min - 1 - std::abs(r.min))}) {
      const std::string e = usageError({option, bad});
      EXPECT_EQ(e.rfind(option + ":", 0), 0u) << option << " " << bad << ": " << e;
    }
    const std::string from = ModelParameter::optionName(r.name);
    for (const std::string& bad : {std::string("nan"), std::string("1e999"), text(2 * r.max + 1)}) {
      const std::string e = usageError({"--continue-from", from + "=" + bad});
      EXPECT_EQ(e.rfind("--continue-from " + from + ":", 0), 0u) << from << " " << bad << ": " << e;
    }
  }
}

TEST(ModelRegistry, AnAliasIsTheSameParameterAndTwoNamesOfOneAreRefused) {
  const GaitModel base = buildModel(ModelSpec());
  ModelSpec by_alias, by_name;
  by_alias.set("gamma", 0.3);
  by_name.set("knee_damping", 0.3);
  EXPECT_EQ(buildModel(by_alias).parameters.legs[1].knee_damping_nms,
            buildModel(by_name).parameters.legs[1].knee_damping_nms);
  EXPECT_NE(usageError({"--gamma", "0.2", "--knee-damping", "0.2"}).find("give one"),
            std::string::npos);
  EXPECT_NE(base.parameters.legs[1].knee_damping_nms, 0.3);
}

// A both-legs row applies before its legs' rows, whatever the order given.
TEST(ModelRegistry, ABothLegsRowAppliesBeforeItsLegs) {
  ModelSpec s;
  s.set("inner_knee_damping", 0.4);
  s.set("knee_damping", 0.1);
  const GaitModel m = buildModel(s);
  EXPECT_EQ(m.parameters.legs[0].knee_damping_nms, 0.4);
  EXPECT_EQ(m.parameters.legs[1].knee_damping_nms, 0.1);
}

TEST(ModelRegistry, EveryRowIsAFitParameterAndAContinuationName) {
  for (const ModelParameter& r : modelParameters()) {
    EXPECT_NE(findFitParameter(r.name), nullptr) << r.name;
    EXPECT_NE(findFitParameter(ModelParameter::optionName(r.name)), nullptr) << r.name;
    for (const std::string& a : r.aliases) EXPECT_EQ(findFitParameter(a), findFitParameter(r.name));
  }
  EXPECT_EQ(fitParameters().size(), modelParameters().size());
}

// Every row of the walker, its legs and its controller in the JSON model block, with its unit and
// its source (option, urdf or default).
TEST(ModelRegistry, TheModelBlockHasEveryRowAndItsSource) {
  const Value v = modelBlock(
      {"--model", "robot", "--hip-damping", "0.05", "--outer-knee-damping", "0.2"})["parameters"];
  for (const ModelParameter& r : modelParameters()) {
    if (r.group == ParameterGroup::kBothLegs) {
      EXPECT_FALSE(v.has(r.name)) << r.name << ": its legs' rows hold it";
      continue;
    }
    ASSERT_TRUE(v.has(r.name)) << r.name;
    EXPECT_EQ(v[r.name]["unit"].asString(), r.unit) << r.name;
    const std::string source = v[r.name]["source"].asString();
    if (r.name == "hip_damping" || r.name == "outer_knee_damping")
      EXPECT_EQ(source, "option") << r.name;
    else
      EXPECT_EQ(source, r.inUrdf() ? "urdf" : "default") << r.name;
  }
  EXPECT_DOUBLE_EQ(v["hip_damping"]["value"].asNumber(), 0.05);
  EXPECT_DOUBLE_EQ(v["outer_knee_damping"]["value"].asNumber(), 0.2);
  EXPECT_DOUBLE_EQ(v["k"]["value"].asNumber(), 3.0);  // the robot's default
  // A both-legs option marks both legs' rows.
  const Value u = modelBlock({"--knee-offset-deg", "1"})["parameters"];
  EXPECT_EQ(u["inner_knee_offset_deg"]["source"].asString(), "option");
  EXPECT_EQ(u["outer_knee_offset_deg"]["source"].asString(), "option");
  EXPECT_NEAR(u["outer_knee_offset_deg"]["value"].asNumber(), 1.0, 1e-12);
}

TEST(ModelRegistry, DocsModelMdHoldsTheRegistryTable) {
  std::ifstream in(std::string(WALKER_REPO_DIR) + "/docs/model.md");
  ASSERT_TRUE(in) << WALKER_REPO_DIR << "/docs/model.md";
  std::stringstream text;
  text << in.rdbuf();
  const std::string table = registryMarkdownTable();
  EXPECT_NE(text.str().find(table), std::string::npos)
      << "docs/model.md's registry table differs from the registry; it should read:\n"
      << table;
}
