#include "walker_sim/package_files.h"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>

#include <walker_ros_utils/own_executable.h>

namespace walker_sim {
namespace {
constexpr int kMaxCrawlDepth = 4;

bool isDirectory(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// stat only: opening a FIFO found there would block.
bool isRegularFile(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string::size_type begin = 0;
  while (begin <= text.size()) {
    const std::string::size_type end = std::min(text.find(separator, begin), text.size());
    if (end > begin) parts.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return parts;
}

std::vector<std::string> envList(const char* name) {
  const char* value = std::getenv(name);
  return value ? split(value, ':') : std::vector<std::string>{};
}

std::string baseName(const std::string& path) {
  const std::string::size_type end = path.find_last_not_of('/');
  if (end == std::string::npos) return "";
  const std::string::size_type slash = path.rfind('/', end);
  return path.substr(slash == std::string::npos ? 0 : slash + 1, end - slash);
}

// rospack's crawl: a package directory ends the descent; CATKIN_IGNORE hides a tree.
void crawl(const std::string& dir, const std::string& package, int depth,
           std::vector<std::string>* found) {
  if (isRegularFile(dir + "/CATKIN_IGNORE")) return;
  if (isRegularFile(dir + "/package.xml")) {
    if (baseName(dir) == package) found->push_back(dir);
    return;
  }
  if (depth >= kMaxCrawlDepth) return;
  DIR* handle = ::opendir(dir.c_str());
  if (!handle) return;
  std::vector<std::string> children;
  while (const dirent* entry = ::readdir(handle))
    if (entry->d_name[0] != '.') children.push_back(dir + "/" + entry->d_name);
  ::closedir(handle);
  std::sort(children.begin(), children.end());
  for (const std::string& child : children)
    if (isDirectory(child)) crawl(child, package, depth + 1, found);
}

// The package in the source spaces a devel space's .catkin marker lists.
void addSourceSpaces(const std::string& prefix, const std::string& package,
                     std::vector<std::string>* dirs) {
  std::ifstream marker(prefix + "/.catkin");
  std::string sources;
  if (marker && std::getline(marker, sources))
    for (const std::string& source : split(sources, ';')) crawl(source, package, 0, dirs);
}

// <prefix> of <prefix>/lib/<pkg>/<exe>; empty when /proc/self/exe cannot be read.
std::string executablePrefix() {
  std::string path = walker_ros_utils::ownExecutablePath();
  for (int level = 0; level < 3; ++level) {
    const std::string::size_type slash = path.rfind('/');
    if (slash == std::string::npos || slash == 0) return "";
    path.erase(slash);
  }
  return path;
}
}  // namespace

std::vector<std::string> packageSearchDirs(const std::string& package) {
  std::vector<std::string> dirs;
  for (const std::string& entry : envList("ROS_PACKAGE_PATH")) {
    if (baseName(entry) == package) dirs.push_back(entry);
    dirs.push_back(entry + "/" + package);
  }
  std::vector<std::string> prefixes = envList("CMAKE_PREFIX_PATH");
  const std::string own_prefix = executablePrefix();
  if (!own_prefix.empty()) prefixes.push_back(own_prefix);
  for (const std::string& prefix : prefixes) dirs.push_back(prefix + "/share/" + package);
  for (const std::string& prefix : prefixes) addSourceSpaces(prefix, package, &dirs);
  return dirs;
}

std::string findPackageFile(const std::string& package, const std::string& relative_path,
                            std::vector<std::string>* searched) {
  for (const std::string& dir : packageSearchDirs(package)) {
    if (searched) searched->push_back(dir);
    const std::string path = dir + "/" + relative_path;
    if (isRegularFile(path)) return path;
  }
  return "";
}

}  // namespace walker_sim
