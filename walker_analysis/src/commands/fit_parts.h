// fit's pieces beyond the gait figures (fit_bag.cpp): the recorded walk as data (--bag), its
// report, and the relative bounds of --free.
#pragma once

#include <memory>
#include <string>

#include "command_parts.h"
#include "walker_analysis/fit.h"
#include "walker_analysis/recorded_walk.h"

namespace walker_sim {
namespace analysis {
namespace command {
void addRecordedWalkOptions(OptionParser& p);
// --bag's walk: read (the reader throws naming --bag or the topic), cut into steps, averaged.
std::unique_ptr<RecordedWalkData> recordedWalkData(const OptionParser& p, double tolerance);
// The summary's keys of the walk and the table of residual groups (per stance leg and joint: RMS
// error in deg; per stance leg the step duration).
void recordedWalkSummary(const OptionParser& p, const RecordedWalkData& data, Value* summary);
Table residualGroupTable(const RecordedWalkData& data, const FitResult& f);

// A decimal number of an option's value; throws UsageError "WHAT: 'TEXT' is not a number".
double decimalOf(const std::string& text, const std::string& what);

// One --free item's range text: MIN:MAX, P% (v (1 -+ P/100)) or -A%:+B% around `start` (the
// start model's value). Throws UsageError naming --free and the parameter.
void parseBounds(const std::string& name, const std::string& range, double start, double* lower,
                 double* upper);
}  // namespace command
}  // namespace analysis
}  // namespace walker_sim
