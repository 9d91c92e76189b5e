// Where walker_record may write a bag, checked before anything is opened: by record.launch while
// roslaunch reads it (walker_record --check-bag-hex, before any node starts) and by walker_record
// itself at start. ROS-free (the file system only), unit-tested in test_bag_path.
#pragma once

#include <string>

namespace walker_sim {
struct BagPathCheck {
  // The bag's file: `requested` with ".bag" appended when it does not end so, made absolute
  // against the base directory. Empty when `requested` is (the recorder then names the bag
  // walker_YYYY-MM-DD-HH-MM-SS.bag in the base directory).
  std::string path;
  // Why the bag cannot be written there (one line, no trailing period); empty when it can.
  std::string error;
};

// Checks `requested` (a bag path, relative to `base_dir`): it must be printable on one line (no
// control character), name a file (not end in '/', '.' or '..'), in an existing directory this
// process can create files in (tried with a temporary file, removed at once), with a name short
// enough for that file system with ".active" appended; the bag must not exist as anything but a
// regular file, and its ".active" file (a recording that did not end) must not exist at all.
BagPathCheck checkBagPath(const std::string& requested, const std::string& base_dir);

// s with its control characters written as \n, \t, \r or \xNN: what the error lines show.
std::string printablePath(const std::string& s);

// ROS_HOME, else $HOME/.ros: roslaunch's working directory for the nodes it starts.
std::string rosHomeDirectory();
}  // namespace walker_sim
