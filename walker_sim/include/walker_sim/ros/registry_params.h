// The model registry's rows that a node reads as ROS parameters (model_registry.h,
// plantParameters(): the walker's rows that are not in the URDF), as entries of the node's
// parameter table, each bound to the node's list of settings (readTable reads it). The simulator
// and the emulator share them, so a row added to the registry is a parameter of both, with its
// name, default, range, unit and meaning.
#pragma once

#include <walker_ros_utils/param_table.h>

#include <algorithm>
#include <string>
#include <vector>

#include "walker_sim/model_registry.h"

namespace walker_sim {
inline std::vector<walker_ros_utils::ParamSpec> registryParamSpecs() {
  std::vector<walker_ros_utils::ParamSpec> specs;
  for (const ModelParameter* r : plantParameters())
    specs.push_back(walker_ros_utils::numberParam(r->name.c_str(), r->default_value, r->min, r->max,
                                                  r->unit.c_str(), r->meaning.c_str()));
  return specs;
}

// `table` with the registry's entries inserted before the entry named `before`, each bound
// (ParamSpec::set): readTable() puts its value into options.*settings as the setting of its row,
// under its ROS name ("~slope_deg"), in the registry's order (a setting read again replaces its
// first reading).
template <class Options>
walker_ros_utils::ParamTable withRegistryParams(walker_ros_utils::ParamTable table,
                                                const char* before,
                                                std::vector<ParameterSetting> Options::*settings) {
  auto specs = registryParamSpecs();
  const auto registry = plantParameters();
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const ModelParameter* r = registry[i];
    specs[i] = specs[i].set<Options>([r, settings](double x, Options* o) {
      std::vector<ParameterSetting>& read = o->*settings;
      const ParameterSetting setting{r, x, "~" + r->name};
      for (ParameterSetting& s : read) {
        if (s.parameter == r) {
          s = setting;
          return;
        }
      }
      read.push_back(setting);
    });
  }
  const auto at = std::find_if(table.begin(), table.end(),
                               [before](const auto& s) { return std::string(s.name) == before; });
  table.insert(at, specs.begin(), specs.end());
  return table;
}

}  // namespace walker_sim
