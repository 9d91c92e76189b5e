// model: the model block alone, the one every other command's report holds under "model" (link
// lengths, joint parameters, the controller's gain), for the model options given: the model is
// built (a --urdf read and checked as everywhere) and no gait is computed. walker_bag_report reads
// its stick figure's link lengths and knee offsets from it.
#include "command_parts.h"

namespace walker_sim {
namespace analysis {
namespace command {
void modelOptions(OptionParser& p) {
  addModelOptions(p);
  addOutputOptions(p);
}

Report model(const OptionParser& p) {
  const GaitModel m = buildModel(modelSpec(p));
  Report r;
  r.title = "Model (as every command reports it; no gait computed)";
  r.summary.set("model", modelSummary(m));
  return r;
}

}  // namespace command
}  // namespace analysis
}  // namespace walker_sim
