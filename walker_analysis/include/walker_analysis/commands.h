// The subcommands of walker_analysis. Each parses its options and returns one Report, which the
// tool renders as a table, JSON (--json) or CSV (--csv). Kept in the library so tests run the
// same code as the tool.
#pragma once

#include <string>
#include <vector>

#include "walker_analysis/report.h"

namespace walker_sim {
namespace analysis {
struct CommandInfo {
  std::string name;
  std::string summary;
};
const std::vector<CommandInfo>& commands();

struct CommandOutput {
  Report report;
  Format format = Format::kText;
  bool csv_header = true;
  bool help = false;  // --help was asked: help_text holds it, the report is empty
  std::string help_text;
};

class OptionParser;
// A command whose code lives in another library: its options and its run.
struct CommandHandlers {
  void (*options)(OptionParser&) = nullptr;
  Report (*run)(const OptionParser&) = nullptr;
};
// `fit`'s handlers (walker_analysis_fitting's registerFitCommand() sets them).
void setFitCommand(const CommandHandlers& handlers);
// `bag-steps`' handlers (walker_analysis_fitting's registerBagStepsCommand() sets them).
void setBagStepsCommand(const CommandHandlers& handlers);

// Throws UsageError (bad options) or std::invalid_argument (bad model values); both name the
// option.
CommandOutput runCommand(const std::string& name, const std::vector<std::string>& args);

// The executable's main: dispatch, rendering, exit codes (0 ok, 1 failure, 2 usage).
int walkerAnalysisMain(int argc, char** argv);

}  // namespace analysis
}  // namespace walker_sim
