// walker_analysis_startup_bench: whole-process wall time of walker_analysis commands against a
// process that only starts and exits (this program run with --exit: libc and libstdc++ only),
// spawned and waited for in turn, medians. Issue 17's goal: `walker_analysis limit-cycle` within
// 2 ms of the bare process.
//
//   walker_analysis_startup_bench [--runs N]      (beside walker_analysis: rosrun or make bench)
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <walker_ros_utils/own_executable.h>

extern char** environ;

namespace {
// Wall time of one run, ms; -1 when it did not exit 0. Its output goes to /dev/null.
double runOnce(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int err = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) return -1;
  int status = 0;
  waitpid(pid, &status, 0);
  const auto t1 = std::chrono::steady_clock::now();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1;
  return std::chrono::duration<double, std::milli>(t1 - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--exit") == 0) return 0;
  int runs = 100;
  if (argc == 3 && std::strcmp(argv[1], "--runs") == 0) runs = std::atoi(argv[2]);
  if (runs < 1 || runs > 100000 || (argc != 1 && argc != 3)) {
    std::fprintf(stderr, "usage: walker_analysis_startup_bench [--runs N]   (N in 1..100000)\n");
    return 2;
  }
  const std::string dir = walker_ros_utils::ownExecutableDirectory();
  const std::string tool = dir + "walker_analysis";
  struct Case {
    const char* label;
    std::vector<std::string> argv;
    std::vector<double> ms;
  };
  std::vector<Case> cases = {
      {"a process that starts and exits", {dir + "walker_analysis_startup_bench", "--exit"}, {}},
      {"walker_analysis --help", {tool, "--help"}, {}},
      {"walker_analysis limit-cycle", {tool, "limit-cycle"}, {}},
      {"walker_analysis limit-cycle --json", {tool, "limit-cycle", "--json"}, {}},
      {"walker_analysis fit --help (walker_analysis_fit)", {tool, "fit", "--help"}, {}},
  };
  double load = 0;
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &load) != 1) load = 0;
    std::fclose(f);
  }
  std::printf(
      "walker_analysis_startup_bench: whole-process wall time, %d runs each in turn, "
      "medians (load average %.2f)\n",
      runs, load);
  for (int i = 0; i < runs; ++i)
    for (Case& c : cases) {
      const double ms = runOnce(c.argv);
      if (ms < 0) {
        std::fprintf(stderr, "walker_analysis_startup_bench: %s failed\n", c.label);
        return 1;
      }
      c.ms.push_back(ms);
    }
  const double bare = median(cases[0].ms);
  for (const Case& c : cases) {
    const double m = median(c.ms);
    std::printf("  %-52s %7.2f ms", c.label, m);
    if (&c != &cases[0]) std::printf("  (+%.2f ms)", m - bare);
    if (std::string(c.label) == "walker_analysis limit-cycle")
      std::printf("  [goal within 2 ms of the bare process: %s]",
                  m - bare <= 2.0 ? "met" : "missed");
    std::printf("\n");
  }
  return 0;
}
