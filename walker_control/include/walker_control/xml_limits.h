// Limits on XML text before it reaches urdfdom, ROS-free: the simulator, the driver, the analysis
// tool and the controller node check every URDF (a file or /robot_description) with these first.
//
// urdfdom parses with TinyXML 2.6, which recurses once per element level without a limit (a
// file nested ~40,000 deep overflows an 8 MiB stack), reads past the end of the text after an
// unterminated comment, CDATA section or attribute value, and lets a numeric entity ("&#...;")
// swallow everything up to the next ';'. checkXmlText accepts only a strict subset of XML on which
// TinyXML reads the same tags, comments and attribute values as this scan, so the depth it counts
// is the depth TinyXML will recurse to; it keeps O(max_depth) memory and never recurses.
#pragma once

#include <cstddef>
#include <string>

namespace walker_control {
// The walker's URDFs are ~10 kB and nest 5 deep (robot > link > visual > geometry > box); these
// leave two orders of magnitude for comments, meshes' names and gazebo tags, and keep TinyXML's
// recursion (~200 bytes of stack per level) and its DOM (~10x the text) small.
constexpr std::size_t kXmlMaxBytes = 1u << 20;  // 1 MiB
constexpr int kXmlMaxDepth = 64;

struct XmlLimits {
  std::size_t max_bytes = kXmlMaxBytes;
  int max_depth = kXmlMaxDepth;
};

// "" when `text` is within the limits and well-formed; otherwise one line saying what is wrong
// and where, without naming the source (the caller prefixes the file or parameter), e.g.
// "XML nested 100000 deep (at most 64 allowed)", "a NUL byte at offset 12: not a text file",
// "1500000 bytes (at most 1048576 allowed)", "not well-formed XML at line 3, column 7: ...".
std::string checkXmlText(const std::string& text, const XmlLimits& limits = XmlLimits());

// The orientations of a URDF (every <origin rpy> angle): at most one turn either way.
constexpr double kUrdfMaxAngle_rad = 6.283185307179586;

// checkXmlText, then the numbers of a URDF before urdfdom reads them (it takes <mass value="nan">
// and "1e999" as 0): every numeric attribute inside a link, a joint or a material (origin xyz and
// rpy, mass, inertia, axis, limit, dynamics, safety_controller, calibration, mimic, the
// geometries' sizes, color) must be decimal numbers a double holds (no "nan", "inf", "0x10",
// "1e999" or "1e-999"), and every rpy angle within kUrdfMaxAngle_rad. "" or one line naming the
// link or joint, the element and its value, why, and the line, e.g.
// "link 'inner_thigh': <mass value="nan">: 'nan' is not a decimal number (line 52)".
std::string checkUrdfText(const std::string& text, const XmlLimits& limits = XmlLimits());

// Reads the regular file `path` (at most max_bytes) into *text: "" on success, otherwise why, e.g.
// "not a regular file (a directory)", "larger than 1048576 bytes (at most 1048576 allowed)",
// "No such file or directory". Directories, devices (/dev/zero), FIFOs and sockets are refused
// without reading from them; at most max_bytes + 1 bytes are read, so the call never blocks on or
// loops over an endless input.
std::string readTextFile(const std::string& path, std::size_t max_bytes, std::string* text);

}  // namespace walker_control
