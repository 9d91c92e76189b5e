#include "walker_sim/ros/bag_path.h"

#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace walker_sim {
namespace {
constexpr char kActiveSuffix[] = ".active";
constexpr size_t kActiveSuffixLength = sizeof(kActiveSuffix) - 1;

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string parentOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

std::string fileTypeOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Empty when a file can be made in dir: a temporary one is made and removed.
std::string cannotWriteInto(const std::string& dir) {
  std::string name = dir + "/.walker_record_probe_XXXXXX";
  std::vector<char> buffer(name.begin(), name.end());
  buffer.push_back('\0');
  const int fd = mkstemp(buffer.data());
  if (fd < 0) return std::strerror(errno);
  close(fd);
  unlink(buffer.data());
  return "";
}

BagPathCheck refused(const std::string& why) { return {"", why}; }
}  // namespace

std::string printablePath(const std::string& s) {
  std::string out;
  for (const char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '\n')
      out += "\\n";
    else if (c == '\t')
      out += "\\t";
    else if (c == '\r')
      out += "\\r";
    else if (u < 0x20 || u == 0x7f) {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", u);
      out += hex;
    } else
      out += c;
  }
  return out;
}

std::string rosHomeDirectory() {
  const char* ros_home = std::getenv("ROS_HOME");
  if (ros_home != nullptr && *ros_home != '\0') return ros_home;
  const char* home = std::getenv("HOME");
  if (home == nullptr || *home == '\0') {
    const passwd* pw = getpwuid(getuid());
    home = pw != nullptr ? pw->pw_dir : "/";
  }
  return std::string(home) + "/.ros";
}

BagPathCheck checkBagPath(const std::string& requested, const std::string& base_dir) {
  for (const char c : requested) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f)
      return refused("contains a control character (" + printablePath(std::string(1, c)) +
                     "): a bag's name must fit on one line");
  }
  std::string path;
  std::string dir;
  if (requested.empty()) {
    dir = base_dir;
  } else {
    const std::string name = requested.substr(requested.find_last_of('/') + 1);
    if (name.empty() || name == "." || name == "..")
      return refused("names a directory, not a file (give DIR/NAME.bag)");
    path = requested[0] == '/' ? requested : base_dir + "/" + requested;
    if (!endsWith(path, ".bag")) path += ".bag";
    dir = parentOf(path);
  }
  struct stat st;
  if (stat(dir.c_str(), &st) != 0) {
    if (errno == ENOENT) return refused("no such directory " + printablePath(dir));
    if (errno == ENOTDIR) return refused(printablePath(dir) + " is not a directory");
    return refused("cannot use the directory " + printablePath(dir) + ": " + std::strerror(errno));
  }
  if (!S_ISDIR(st.st_mode)) return refused(printablePath(dir) + " is not a directory");
  if (!path.empty()) {
    const long name_max = pathconf(dir.c_str(), _PC_NAME_MAX);
    const size_t longest = name_max > 0 ? static_cast<size_t>(name_max) : NAME_MAX;
    const size_t name_length = path.size() - path.find_last_of('/') - 1;
    if (name_length + kActiveSuffixLength > longest)
      return refused("the file name is " + std::to_string(name_length) + " bytes long: at most " +
                     std::to_string(longest - kActiveSuffixLength) +
                     " here (the recorder writes NAME" + kActiveSuffix + " first)");
    if (path.size() + kActiveSuffixLength >= PATH_MAX)
      return refused("the path is " + std::to_string(path.size()) + " bytes long: at most " +
                     std::to_string(PATH_MAX - 1 - kActiveSuffixLength));
    if (stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
      return refused(printablePath(path) + " is " + fileTypeOf(st.st_mode) + ", not a bag file");
    const std::string active = path + kActiveSuffix;
    if (lstat(active.c_str(), &st) == 0)
      return refused(printablePath(active) +
                     " exists (a recording that did not end: `rosbag reindex` it, or "
                     "remove it)");
  }
  const std::string unwritable = cannotWriteInto(dir);
  if (!unwritable.empty())
    return refused("cannot write into " + printablePath(dir) + ": " + unwritable);
  return {path, ""};
}
}  // namespace walker_sim
