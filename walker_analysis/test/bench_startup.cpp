// walker_analysis_startup_bench: whole-process wall time of walker_analysis commands against a
// process that only starts and exits (this program run with --exit: libc and libstdc++ only),
// spawned and waited for in turn, medians. Issue 17's goal: `walker_analysis limit-cycle` within
// 2 ms of the bare process.
//
//   walker_analysis_startup_bench [--runs N]      (beside walker_analysis: rosrun or make bench)
//
// --runs is read as walker_analysis reads an integer: decimal, 1..100000; anything else is one
// line naming --runs, exit 2. The bench links nothing of the suite (its bare process would load
// it too), so the few lines of that reading are its own.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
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

constexpr const char* kProgram = "walker_analysis_startup_bench";
constexpr long kMinRuns = 1, kMaxRuns = 100000;

// --runs N: [+-]digits and nothing else, as walker_analysis reads its integers ("0x10", "1e3",
// "5x", " 5" and "" are refused), in [kMinRuns, kMaxRuns]; false after one line naming --runs.
bool parseRuns(const char* text, int* runs) {
  const std::string t(text);
  const std::size_t sign = !t.empty() && (t[0] == '+' || t[0] == '-') ? 1 : 0;
  if (t.size() == sign || t.find_first_not_of("0123456789", sign) != std::string::npos) {
    std::fprintf(stderr, "%s: --runs: expected a decimal integer (like 50), got '%s'\n", kProgram,
                 text);
    return false;
  }
  long n = 0;
  const char* first = t.data() + (t[0] == '+' ? 1 : 0);  // from_chars takes '-' but no '+'
  const std::from_chars_result r = std::from_chars(first, t.data() + t.size(), n);
  if (r.ec != std::errc() || n < kMinRuns || n > kMaxRuns) {
    std::fprintf(stderr, "%s: --runs: %s is out of range [%ld, %ld]\n", kProgram, text, kMinRuns,
                 kMaxRuns);
    return false;
  }
  *runs = static_cast<int>(n);
  return true;
}
}  // namespace

// Exit status 0 done, 1 a run failed, 2 bad arguments (one line on stderr).
int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--exit") == 0) return 0;
  int runs = 100;
  bool runs_given = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::printf("usage: %s [--runs N]   (N in %ld..%ld, default %d)\n", kProgram, kMinRuns,
                  kMaxRuns, runs);
      return 0;
    }
    if (std::strcmp(argv[i], "--runs") != 0) {
      std::fprintf(stderr, "%s: unexpected argument '%s' (usage: %s [--runs N])\n", kProgram,
                   argv[i], kProgram);
      return 2;
    }
    if (runs_given) {
      std::fprintf(stderr, "%s: --runs given twice\n", kProgram);
      return 2;
    }
    runs_given = true;
    if (i + 1 >= argc) {
      std::fprintf(stderr, "%s: --runs needs a value (N in %ld..%ld)\n", kProgram, kMinRuns,
                   kMaxRuns);
      return 2;
    }
    if (!parseRuns(argv[++i], &runs)) return 2;
  }
  const std::string dir = walker_ros_utils::ownExecutableDirectory();
  if (dir.empty()) {
    std::fprintf(stderr, "%s: cannot read /proc/self/exe: where is walker_analysis?\n", kProgram);
    return 1;
  }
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
