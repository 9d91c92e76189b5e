// Builds the walker's parameters from its URDF (walker_description/urdf/*.urdf or any URDF of the
// same tree, docs/conventions.md): the outer pair summed into one planar leg, lengths from the
// joint origins, centres of mass projected on the leg axis, pitch inertias about the centre of
// mass, knee offsets from the knee joints' lower limits, the hip's and the knees' damping and the
// hip's friction from <dynamics> (knee friction is refused: the model has none). The URDF has no
// place for the hip motor's rotor inertia and gear ratio: they stay at their defaults.
#pragma once

#include <stdexcept>
#include <string>

#include "walker_sim/parameters.h"

namespace walker_sim {
class UrdfError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throw UrdfError naming the missing or non-physical link or joint. The text is checked first
// (walker_control/xml_limits.h: at most 1 MiB, nested at most 64 deep, UTF-8 text without NUL,
// well-formed): a text that breaks a limit throws UrdfError saying which, before urdfdom parses.
WalkerParameters loadWalkerFromUrdfString(const std::string& urdf_xml);
// The same from a file: directories, devices, FIFOs and files over 1 MiB are refused unread;
// the message names the file.
WalkerParameters loadWalkerFromUrdfFile(const std::string& path);

}  // namespace walker_sim
