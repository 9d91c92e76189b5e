#include "walker_analysis/provenance.h"

#include <mutex>
#include <utility>

#include WALKER_ANALYSIS_BUILD_INFO  // build_info.h, written at build time (CMakeLists.txt)
#include "walker_analysis/sha256.h"

namespace walker_sim {
namespace analysis {
namespace {
std::vector<std::string>& storedCommandLine() {
  static std::vector<std::string> argv;
  return argv;
}

struct UrdfReads {
  std::mutex mutex;
  std::vector<std::pair<std::string, std::string>> reads;  // path, sha256
};
UrdfReads& urdfReads() {
  static UrdfReads r;
  return r;
}
}  // namespace

const char* packageVersion() { return WALKER_ANALYSIS_VERSION; }
const char* gitCommit() { return WALKER_ANALYSIS_GIT_COMMIT; }

std::string versionLine(const std::string& program) {
  return program + " " + packageVersion() + " (git " + gitCommit() + ")";
}

void setCommandLine(const std::vector<std::string>& argv) { storedCommandLine() = argv; }
const std::vector<std::string>& commandLine() { return storedCommandLine(); }

void recordUrdfRead(const std::string& path, const std::string& bytes) {
  recordUrdfHash(path, sha256Hex(bytes));
}

void recordUrdfHash(const std::string& path, const std::string& sha256) {
  std::pair<std::string, std::string> read(path, sha256);
  UrdfReads& r = urdfReads();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& known : r.reads)
    if (known == read) return;
  r.reads.push_back(std::move(read));
}

void clearUrdfReads() {
  UrdfReads& r = urdfReads();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.reads.clear();
}

Value provenance(const std::string& program, const std::vector<std::string>& command_line) {
  Value v = Value::object();
  v.set("program", program);
  v.set("version", packageVersion());
  v.set("git_commit", gitCommit());
  Value argv = Value::array();
  for (const std::string& a : command_line) argv.push(a);
  v.set("command_line", argv);
  Value urdfs = Value::array();
  {
    UrdfReads& r = urdfReads();
    std::lock_guard<std::mutex> lock(r.mutex);
    for (const auto& read : r.reads) {
      Value u = Value::object();
      u.set("path", read.first);
      u.set("sha256", read.second);
      urdfs.push(u);
    }
  }
  v.set("model", urdfs.size() ? "URDF" : "built-in table (no URDF read)");
  v.set("urdfs", urdfs);
  return v;
}

}  // namespace analysis
}  // namespace walker_sim
