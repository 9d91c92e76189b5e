// Where the running program is (/proc/self/exe), and the programs beside it: a package's programs
// are in one directory (devel/lib/<package>/, <prefix>/lib/<package>/), so one finds another
// there, not by a path compiled in or by $PATH. Header-only and ROS-free (libc and libstdc++
// only): for walker_analysis, its start-up benchmark, walker_sim's package_files.cpp, the driver's
// latency benchmark and the tests' support (param_table_checks.h).
#pragma once

#include <unistd.h>

#include <string>
#include <vector>

namespace walker_ros_utils {
// The running executable's absolute path, symbolic links resolved (the kernel's
// /proc/self/exe); "" when it cannot be read.
inline std::string ownExecutablePath() {
  for (std::size_t size = 4096; size <= (1u << 16); size *= 2) {
    std::vector<char> buf(size);
    const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size());
    if (n <= 0) return "";
    // readlink does not say when it cut the path short: a path that fills the buffer may have.
    if (static_cast<std::size_t>(n) < buf.size())
      return std::string(buf.data(), static_cast<std::size_t>(n));
  }
  return "";
}

// The directory of the running executable, with its trailing '/' ("/opt/walker/lib/walker_sim/");
// "" when it cannot be read.
inline std::string ownExecutableDirectory() {
  const std::string self = ownExecutablePath();
  const std::string::size_type slash = self.rfind('/');
  return slash == std::string::npos ? std::string() : self.substr(0, slash + 1);
}

// The program `name` beside the running one (whether or not it exists); "" when the running
// one's directory cannot be read.
inline std::string siblingExecutable(const std::string& name) {
  const std::string dir = ownExecutableDirectory();
  return dir.empty() ? std::string() : dir + name;
}
}  // namespace walker_ros_utils
