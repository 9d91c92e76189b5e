// The registry of the model's parameters: one row per number a user may set (name, unit, which
// leg, range, default, meaning, its place in the URDF), in the spirit of Drake's named vectors.
// Every consumer reads it: walker_analysis's model options and their --help, `fit --free`,
// `--continue-from` and the continuation, the simulator's and the emulator's ROS parameters,
// walker_section5_core, the JSON model summary and docs/model.md's table (held to it by a test).
// A row added here appears in all of them without another edit.
//
// One name per parameter: `hip_damping` is walker_analysis's --hip-damping, `fit --free
// hip-damping=..`, the ROS parameter ~hip_damping and the model summary's "hip_damping". Older
// names stay readable as aliases (--gamma, --restitution, ~heel_strike_velocity_factor).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <walker_control/self_excitation_law.h>

#include "walker_sim/parameters.h"

namespace walker_sim {
// What a row reads and changes: the walker and its controller.
struct ModelValues {
  WalkerParameters parameters;
  walker_control::SelfExcitationConfig control;
};

enum class ParameterGroup {
  kController,  // the self-excitation law (k, the torque limit)
  kWalker,      // the floor, the heel strike, the hip and its motor
  kBothLegs,    // sets the inner and the outer leg's row to one value
  kInnerLeg,
  kOuterLeg,
};

struct ModelParameter {
  std::string name;                  // snake_case: hip_damping
  std::vector<std::string> aliases;  // older names, still read
  std::string unit;                  // the unit its values are given in ("" for a ratio)
  ParameterGroup group;
  double min, max;  // allowed, closed, in `unit`
  // The value of a model that does not say (NaN: the model's own, from its URDF or by its rule).
  double default_value;
  std::string default_text;
  std::string meaning;
  std::string urdf;  // where a URDF holds it, or "not in the URDF"
  // Both-legs rows: the inner and the outer leg's rows it sets.
  std::string inner_row, outer_row;
  std::function<double(const ModelValues&)> get;  // in `unit` (both legs: the inner leg's)
  std::function<void(ModelValues*, double)> set;  // from `unit` (both legs: both equal)

  // --hip-damping's "hip-damping" (and the same of an alias).
  static std::string optionName(const std::string& name);
  bool inRange(double x) const { return x >= min && x <= max; }  // false for NaN
  // "[0, 100] N m s/rad"
  std::string rangeText() const;
  // "--hip-damping: 1e+300 is out of range [0, 100] N m s/rad" style, under the name given.
  std::string outOfRangeText(const std::string& given_name, double value) const;
  bool inUrdf() const { return urdf.rfind("not ", 0) != 0; }
};

// Every row, in the order they apply (both-legs rows before their legs').
const std::vector<ModelParameter>& modelParameters();

// The row of a name, an alias, or either with '-' for '_'; nullptr when none.
const ModelParameter* findModelParameter(const std::string& name);

// The rows of the walker itself (not the controller): what the simulator and the emulator read
// as ROS parameters on top of their URDF.
std::vector<const ModelParameter*> plantParameters();

// Where a model's value came from, for the summaries.
enum class ParameterSource { kDefault, kUrdf, kOption };
const char* sourceName(ParameterSource source);

// A set value, under the name it was given as (an alias keeps its name in messages and reports).
struct ParameterSetting {
  const ModelParameter* parameter;
  double value;
  std::string given_as;
};

// Applies the settings in registry order (a both-legs row before its legs' rows, whatever the
// order given); throws std::invalid_argument naming the parameter when a value is not finite or
// out of its range, or a parameter is given twice (under two of its names).
void applySettings(const std::vector<ParameterSetting>& settings, ModelValues* values);
void applySettings(const std::vector<ParameterSetting>& settings, WalkerParameters* parameters);

// Sets a parameter (by its name or an alias) in `settings`, replacing an earlier setting of it;
// std::logic_error for a name the registry lacks.
void setParameter(std::vector<ParameterSetting>* settings, const std::string& name, double value);
// The value set for a parameter (by any of its names); NaN when not set.
double settingValue(const std::vector<ParameterSetting>& settings, const std::string& name);

// docs/model.md's registry table: | name | unit | leg | range | default | URDF | meaning |.
std::string registryMarkdownTable();

}  // namespace walker_sim
