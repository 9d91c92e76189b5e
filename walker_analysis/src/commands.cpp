#include "walker_analysis/commands.h"

#include <algorithm>
#include <iostream>
#include <new>
#include <sstream>
#include <stdexcept>

#include "commands/command_parts.h"
#include "walker_analysis/cli.h"
#include "walker_analysis/provenance.h"

namespace walker_sim {
namespace analysis {
namespace {
const char* kProgram = "walker_analysis";

struct Command {
  CommandInfo info;
  void (*options)(OptionParser&);
  Report (*run)(const OptionParser&);
};

// fit (Ceres, and rosbag for --bag) lives in walker_analysis_fitting, which registers itself
// (registerFitCommand): walker_analysis's other commands load neither library.
CommandHandlers& fitHandlers() {
  static CommandHandlers h;
  return h;
}
void fitOptionsHook(OptionParser& p) {
  if (!fitHandlers().options)
    throw std::logic_error("fit is not in this program (walker_analysis_fitting is not linked)");
  fitHandlers().options(p);
}
Report fitHook(const OptionParser& p) { return fitHandlers().run(p); }
// bag-steps reads bags (rosbag): walker_analysis_fit's as well.
CommandHandlers& bagStepsHandlers() {
  static CommandHandlers h;
  return h;
}
void bagStepsOptionsHook(OptionParser& p) {
  if (!bagStepsHandlers().options)
    throw std::logic_error(
        "bag-steps is not in this program (walker_analysis_fitting is not linked)");
  bagStepsHandlers().options(p);
}
Report bagStepsHook(const OptionParser& p) { return bagStepsHandlers().run(p); }

const std::vector<Command>& table() {
  using namespace command;
  static const std::vector<Command> t = {
      {{"model",
        "the model block only (link lengths, joint parameters, k) of the model options: no gait"},
       modelOptions,
       model},
      {{"swing-linear",
        "Section 2's linear analysis: critical gains, frequencies, undamped range, modal ratio"},
       swingLinearOptions,
       swingLinear},
      {{"swing-sim",
        "Section 2's swing leg in time: Fig. 3 (no stopper), Fig. 4 (stopper), the k = 1.6 cycle"},
       swingSimOptions,
       swingSim},
      {{"limit-cycle",
        "the periodic gait: fixed point of the step map, Floquet multipliers, gait figures"},
       limitCycleOptions,
       limitCycle},
      {{"k-range", "the stable range of k around --k, and how stability is lost at each end"},
       kRangeOptions,
       kRange},
      {{"sweep", "parameter studies of Section 4 by continuation (Figs. 8, 10, 11, 12, 15)"},
       sweepOptions,
       sweep},
      {{"bifurcation",
        "orbit diagram in k by simulation: step lengths after a transient (period doubling)"},
       bifurcationOptions,
       bifurcation},
      {{"knee-torque",
        "Fig. 7: stance and swing knee torques over a step, knee offsets 0 and 2 deg"},
       kneeTorqueOptions,
       kneeTorque},
      {{"clearance",
        "swing-tip height over a step for several values of a parameter (Figs. 9, 14, 16)"},
       clearanceOptions,
       clearance},
      {{"basin", "which initial step lengths and support-leg rates reach the gait (a grid)"},
       basinOptions,
       basin},
      {{"timestep", "the paper's fixed-step scheme (2 ms, 0.25 ms) against exact event location"},
       timestepOptions,
       timestep},
      {{"simulate",
        "time history of any run as CSV (stick figures, phase planes, comparison with bags)"},
       simulateOptions,
       simulate},
      {{"section5",
        "Section 5 on the core alone: which of 672 starts walk with the hardware controller"},
       section5Options,
       section5},
      {{"merge",
        "join the --json outputs of --shard i/n runs (sweep, basin, bifurcation) into one result"},
       mergeOptions,
       merge},
      {{"fit",
        "free model parameters within bounds fitted to gait figures (global sample, then Ceres)"},
       fitOptionsHook,
       fitHook},
      {{"bag-steps",
        "a recorded walk's steps: from its gait events, else its /joint_states (heel strikes)"},
       bagStepsOptionsHook,
       bagStepsHook},
  };
  return t;
}

std::string toolHelp() {
  std::ostringstream out;
  out << "usage: " << kProgram << " COMMAND [options]   (" << kProgram
      << " COMMAND --help for its options; " << kProgram << " --version)\n\n"
      << "Gait analysis of the self-excited kneed biped (Ono, Takahashi, Shimada, IJRR 2001).\n"
      << "Every command prints a table, one JSON object with --json, or CSV with "
         "--csv.\n\ncommands:\n";
  for (const Command& c : table())
    out << "  " << c.info.name << std::string(14 - c.info.name.size(), ' ') << c.info.summary
        << "\n";
  return out.str();
}
}  // namespace

void setFitCommand(const CommandHandlers& handlers) { fitHandlers() = handlers; }
void setBagStepsCommand(const CommandHandlers& handlers) { bagStepsHandlers() = handlers; }

const std::vector<CommandInfo>& commands() {
  static std::vector<CommandInfo> infos;
  if (infos.empty())
    for (const Command& c : table()) infos.push_back(c.info);
  return infos;
}

CommandOutput runCommand(const std::string& name, const std::vector<std::string>& args) {
  for (const Command& c : table()) {
    if (c.info.name != name) continue;
    OptionParser p(kProgram, name, c.info.summary);
    c.options(p);
    p.parse(args);
    CommandOutput out;
    if (p.helpRequested()) {
      out.help = true;
      out.help_text = p.help();
      return out;
    }
    if (p.flagSet("json") && p.flagSet("csv"))
      throw UsageError("--json and --csv exclude each other");
    out.format =
        p.flagSet("json") ? Format::kJson : (p.flagSet("csv") ? Format::kCsv : Format::kText);
    out.csv_header = !p.flagSet("no-header");
    clearUrdfReads();  // buildModel() records the URDFs this run reads
    out.report = c.run(p);
    // The program's argv when it is this command (argv[0] as run), else (a library call) the
    // command as called.
    std::vector<std::string> argv{kProgram, name};
    argv.insert(argv.end(), args.begin(), args.end());
    const std::vector<std::string>& program = commandLine();
    if (program.size() == argv.size() &&
        std::equal(argv.begin() + 1, argv.end(), program.begin() + 1))
      argv = program;
    out.report.provenance = provenance(kProgram, argv);
    return out;
  }
  throw UsageError("unknown command '" + name + "'\n\n" + toolHelp());
}

namespace {
// The one-line message on stderr; with --json also one JSON object on stdout, so that a caller
// that parses stdout always gets an object: {"error": ..., "exit_code": ..., "command": ...,
// "provenance": ...}.
int failure(const std::string& name, const std::string& message, int exit_code, bool json) {
  std::cerr << kProgram << " " << name << ": " << (exit_code == 1 ? "error: " : "") << message
            << "\n";
  if (json) {
    Value v = Value::object();
    v.set("error", message);
    v.set("exit_code", exit_code);
    v.set("command", name);
    v.set("provenance", provenance(kProgram, commandLine()));  // the URDFs read before it failed
    std::cout << toJson(v, 2) << "\n";
    std::cout.flush();
  }
  return exit_code;
}
}  // namespace

int walkerAnalysisMain(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::cout << toolHelp();
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "--version") {
    // This program's name (walker_analysis, or walker_analysis_fit run by itself).
    const std::string self = argc > 0 && argv[0] ? argv[0] : kProgram;
    if (args.size() > 1) {
      std::cerr << kProgram << ": --version takes no arguments (got '" << args[1] << "')\n";
      return 2;
    }
    std::cout << versionLine(self.substr(self.find_last_of('/') + 1)) << "\n";
    return 0;
  }
  setCommandLine(std::vector<std::string>(argv, argv + argc));
  const std::string name = args[0];
  args.erase(args.begin());
  // Also when the options do not parse: --json anywhere asks for the error as JSON.
  const bool json = std::find(args.begin(), args.end(), "--json") != args.end();
  try {
    const CommandOutput out = runCommand(name, args);
    if (out.help) {
      std::cout << out.help_text;
      return 0;
    }
    // Rendered whole before the first byte is written: a failure prints no partial table.
    const std::string text = render(out.report, out.format, out.csv_header);
    std::cout << text;
    std::cout.flush();
    return 0;
  } catch (const UsageError& e) {
    return failure(name, e.what(), 2, json);
  } catch (const std::invalid_argument& e) {
    return failure(name, e.what(), 2, json);
  } catch (const std::bad_alloc&) {
    return failure(name, "out of memory (ask for fewer points)", 1, json);
  } catch (const std::exception& e) {
    return failure(name, e.what(), 1, json);
  }
}

}  // namespace analysis
}  // namespace walker_sim
