#pragma once
// Finding a catkin package's files at run time, without ROS, in a source, devel or install space.
#include <string>
#include <vector>

namespace walker_sim {

// The directories that may hold `package`'s files, in the order they are searched:
//  1. each entry E of $ROS_PACKAGE_PATH: E itself when it is named `package`, and E/<package>;
//  2. <prefix>/share/<package> for each prefix of $CMAKE_PREFIX_PATH, then for the prefix of the
//     running executable (/proc/self/exe is <prefix>/lib/<pkg>/<exe>);
//  3. the source spaces those prefixes' .catkin markers list (a devel space), crawled as rospack
//     does: a directory named `package` with a package.xml, at most 4 levels down, not below
//     another package, a hidden directory or a CATKIN_IGNORE.
std::vector<std::string> packageSearchDirs(const std::string& package);

// <dir>/<relative_path> of the first directory of packageSearchDirs(package) that has it as a
// regular file; empty when none has it. `searched` (optional) gets every directory looked in.
std::string findPackageFile(const std::string& package, const std::string& relative_path,
                            std::vector<std::string>* searched = nullptr);

}  // namespace walker_sim
