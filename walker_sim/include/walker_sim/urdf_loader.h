// Builds the walker's parameters from its URDF (walker_description/urdf/*.urdf or any URDF of the
// same tree, docs/conventions.md): the outer pair summed into one planar leg, lengths from the
// joint origins, centres of mass projected on the leg axis, pitch inertias about the centre of
// mass, knee offsets from the knee joints' lower limits, damping from <dynamics>.
#pragma once

#include <stdexcept>
#include <string>

#include "walker_sim/parameters.h"

namespace walker_sim {
class UrdfError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throw UrdfError naming the missing or non-physical link or joint.
WalkerParameters loadWalkerFromUrdfString(const std::string& urdf_xml);
WalkerParameters loadWalkerFromUrdfFile(const std::string& path);

}  // namespace walker_sim
