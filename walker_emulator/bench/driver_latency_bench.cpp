// walker_driver_latency_bench: the driver's figures at 1 kHz State frames over a pseudo-terminal
// (issue 6, "Performance"): the device-to-/joint_states latency, the command-to-device latency
// (p50, p99; goal p99 < 1 ms each) and the driver's CPU use.
//
// Self-contained, for `make bench`: it starts a ROS master of its own on a free port (with a
// temporary ROS_HOME/ROS_LOG_DIR), opens a pseudo-terminal as the device (DeviceLogic, the
// emulator's firmware, writing State frames at 1 kHz on an absolute clock), starts
// walker_driver_node (walker_driver's) on its slave, and stands in for the controller (it answers
// every /joint_states with a walker/hip_torque, as walker_control does). Latencies are measured on
// CLOCK_MONOTONIC in this one process: a State frame's write() to the JointState callback (the
// frame is identified by its motor counts), and a HipTorque's publish() to the device's read()
// of its TorqueCommand (identified by its current). CPU: utime + stime of the driver's process
// from /proc over the measurement.
//
//   walker_driver_latency_bench [--duration SECONDS] [--warmup SECONDS]
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <ros/ros.h>
#include <sched.h>
#include <sensor_msgs/JointState.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include <walker_msgs/HipTorque.h>
#include <walker_ros_utils/callback_queues.h>
#include <walker_ros_utils/own_executable.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "walker_driver/latency_window.h"
#include "walker_driver/serial_port.h"
#include "walker_driver/units.h"
#include "walker_emulator/device_logic.h"

namespace {

using walker_driver::LatencyWindow;
using walker_emulator::DeviceLogic;
using walker_emulator::DeviceSample;
using walker_ros_utils::siblingExecutable;
namespace protocol = walker_driver::protocol;

double now() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double wallNow() {  // the clock of ros::Time (the driver stamps /joint_states with it)
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the benchmark
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

void stopChild(pid_t pid) {
  if (pid <= 0) return;
  kill(pid, SIGINT);
  for (int i = 0; i < 50; ++i) {
    if (waitpid(pid, nullptr, WNOHANG) == pid) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
}

int freePort() {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  bind(s, reinterpret_cast<sockaddr*>(&a), sizeof(a));
  socklen_t len = sizeof(a);
  getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  const int port = ntohs(a.sin_port);
  close(s);
  return port;
}

// utime + stime of a process, seconds.
bool cpuSeconds(pid_t pid, double* user, double* system) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(f, line)) return false;
  const std::size_t close_paren = line.rfind(')');
  std::istringstream rest(line.substr(close_paren + 2));
  std::string field;
  std::vector<std::string> fields;
  while (rest >> field) fields.push_back(field);
  if (fields.size() < 13) return false;
  const double tick = static_cast<double>(sysconf(_SC_CLK_TCK));
  *user = std::stod(fields[11]) / tick;  // field 14 of the whole line
  *system = std::stod(fields[12]) / tick;
  return true;
}

// The current a frame index maps to: a sawtooth 1 .. 2000 mA (0.003 .. 6 N m), so that a value
// names one command within 2 s (the benchmark runs the driver without its rate limit).
std::int16_t currentFor(std::uint64_t idx) { return static_cast<std::int16_t>(1 + idx % 2000); }

struct Bench {
  walker_driver::PseudoTerminal pty;
  std::mutex device_mutex;
  DeviceLogic device;
  std::atomic<bool> running{true};
  std::atomic<bool> measuring{false};
  double t0 = 0.0;

  std::mutex m;                                           // guards everything below
  std::array<double, 65536> sent_at{};                    // State frame k written at, by k mod 2^16
  std::deque<std::pair<std::int16_t, double>> published;  // HipTorque current, publish time
  std::array<double, 65536> sent_at_wall{};
  LatencyWindow to_driver{200000};    // write() -> the driver's read (its JointState stamp)
  LatencyWindow from_driver{200000};  // that stamp -> the JointState callback here
  LatencyWindow state_latency{200000};
  LatencyWindow command_latency{200000};
  std::uint64_t states_written = 0, joint_states = 0, commands_published = 0, commands_matched = 0;
  std::uint64_t unmatched = 0;

  void writer() {
    const double period = 0.001;
    double next = now() + period;
    std::uint64_t k = 0;
    std::uint8_t buf[16 * protocol::kMaxWireFrameSize];
    while (running) {
      timespec ts;
      ts.tv_sec = static_cast<time_t>(next);
      ts.tv_nsec = static_cast<long>((next - static_cast<double>(ts.tv_sec)) * 1e9);
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
      std::size_t n;
      {
        std::lock_guard<std::mutex> lock(device_mutex);
        const std::uint32_t us = static_cast<std::uint32_t>((now() - t0) * 1e6);
        device.tick(us);
        n = device.takeAcks(buf, sizeof(buf));
        DeviceSample s;
        s.motor_counts = static_cast<std::int32_t>(k);
        s.motor_current_ma = device.appliedCurrentMa();
        n += device.makeState(us, s, buf + n, sizeof(buf) - n);
      }
      {
        std::lock_guard<std::mutex> lock(m);
        sent_at[k & 0xFFFF] = now();
        sent_at_wall[k & 0xFFFF] = wallNow();
        ++states_written;
      }
      (void)!write(pty.masterFd(), buf, n);
      ++k;
      next += period;
      if (now() - next > 0.1) next = now() + period;  // far behind: skip
    }
  }

  void reader() {
    std::vector<std::uint8_t> buf(4096);
    while (running) {
      pollfd p{pty.masterFd(), POLLIN, 0};
      if (poll(&p, 1, 20) <= 0) continue;
      const ssize_t n = read(pty.masterFd(), buf.data(), buf.size());
      const double t = now();
      if (n <= 0) continue;
      std::vector<std::int16_t> currents;
      {
        std::lock_guard<std::mutex> lock(device_mutex);
        const std::uint32_t us = static_cast<std::uint32_t>((t - t0) * 1e6);
        device.onBytes(buf.data(), static_cast<std::size_t>(n), us, [&](const protocol::Frame& f) {
          if (const auto* c = std::get_if<protocol::TorqueCommand>(&f.payload)) {
            currents.push_back(c->current_ma);
          }
        });
      }
      std::lock_guard<std::mutex> lock(m);
      // Commands published while the driver was not forwarding (before the Enable) never come.
      while (!published.empty() && t - published.front().second > 0.1) {
        published.pop_front();
        ++unmatched;
      }
      for (const std::int16_t ma : currents) {
        // The first TorqueCommand with a published command's value answers it (the older ones
        // were superseded); keep-alives repeat an answered value and match nothing.
        for (std::size_t i = 0; i < published.size(); ++i) {
          if (published[i].first == ma) {
            if (measuring) command_latency.add(t - published[i].second);
            ++commands_matched;
            unmatched += i;
            published.erase(published.begin(),
                            published.begin() + static_cast<std::ptrdiff_t>(i + 1));
            break;
          }
        }
      }
    }
  }
};

}  // namespace

// One measurement: a master, the driver and the fake device/controller; prints the figures.
// realtime_priority > 0: the driver's process and this process's threads run SCHED_FIFO.
int measure(int argc, char** argv, double duration, double warmup, int realtime_priority);
bool keep_logs = false;

int main(int argc, char** argv) {
  double duration = 10.0;
  double warmup = 2.0;
  int rt = -1;  // -1: both runs, normal scheduling then SCHED_FIFO 50 when permitted
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--duration") && i + 1 < argc)
      duration = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--warmup") && i + 1 < argc)
      warmup = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--keep-logs"))
      keep_logs = true;
    else if (!std::strcmp(argv[i], "--realtime") && i + 1 < argc)
      rt = std::atoi(argv[++i]);
    else {
      std::printf(
          "usage: %s [--duration SECONDS] [--warmup SECONDS] [--realtime PRIORITY] [--keep-logs]\n"
          "  default: one run at normal scheduling, then one at SCHED_FIFO 50 (if "
          "permitted); --realtime 0 or N: only that one\n",
          argv[0]);
      return 2;
    }
  }
  if (rt >= 0) {
    return measure(argc, argv, duration, warmup, rt);
  }
  // Each run in a child process of its own (roscpp initialises once per process).
  int rc = 0;
  for (const int priority : {0, 50}) {
    if (priority > 0) {
      sched_param sp{};
      sp.sched_priority = priority;
      if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
        std::printf("(SCHED_FIFO not permitted here: no real-time run)\n");
        break;
      }
      sp.sched_priority = 0;
      sched_setscheduler(0, SCHED_OTHER, &sp);
    }
    std::fflush(stdout);
    const pid_t child = fork();
    if (child == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      const int r = measure(argc, argv, duration, warmup, priority);
      std::fflush(stdout);
      std::fflush(stderr);
      _exit(r);
    }
    int status = 0;
    waitpid(child, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) rc = 1;
  }
  return rc;
}

namespace {

// ROS_HOME and ROS_LOG_DIR in `tmp`, and a master of our own on a free loopback port (its log in
// `tmp`). Returns the master's pid.
pid_t startMaster(const std::string& tmp) {
  setenv("ROS_HOME", (tmp + "/ros_home").c_str(), 1);
  setenv("ROS_LOG_DIR", (tmp + "/ros_log").c_str(), 1);
  const int port = freePort();
  const std::string master_uri = "http://127.0.0.1:" + std::to_string(port);
  setenv("ROS_MASTER_URI", master_uri.c_str(), 1);
  setenv("ROS_IP", "127.0.0.1", 1);
  return spawn({"rosmaster", "--core", "-p", std::to_string(port)}, tmp + "/master.log");
}

// This process (its threads, created later, inherit it: the stand-in controller; the fake
// device's threads go back to normal) and the driver started after it (all its threads: no
// priority inversion inside it).
bool scheduleRealtime(int realtime_priority) {
  sched_param sp{};
  sp.sched_priority = realtime_priority;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
    std::fprintf(stderr, "bench: SCHED_FIFO %d not permitted\n", realtime_priority);
    return false;
  }
  return true;
}

pid_t startDriver(const std::string& port, const std::string& tmp) {
  // walker_driver's directory beside this package's (devel/lib/<package>/, lib/<package>/).
  const std::string driver_exe = siblingExecutable("../walker_driver/walker_driver_node");
  return spawn({driver_exe, "__name:=walker_driver", "_port:=" + port, "_auto_enable:=true",
                "_max_torque_rate:=1000000.0",
                "_command_source:=walker_driver_latency_bench"},  // this node stands in for it
               tmp + "/driver.log");
}

bool masterAndDriverStarted(pid_t driver, const std::string& tmp) {
  const double master_deadline = now() + 15.0;
  while (!ros::master::check() && now() < master_deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // polling the master's start
  }
  int status = 0;
  if (!ros::master::check() || waitpid(driver, &status, WNOHANG) == driver) {
    std::fprintf(stderr, "bench: the master or the driver did not start (logs in %s)\n",
                 tmp.c_str());
    return false;
  }
  return true;
}

// The stand-in controller: answers every /joint_states with a walker/hip_torque whose current
// names the State frame, and records the state latencies while measuring.
ros::Subscriber answerJointStates(ros::NodeHandle& state_nh, ros::Publisher& pub,
                                  const protocol::DeviceUnits& units, Bench& bench) {
  const double rad_per_count = units.hipRad(1);
  return state_nh.subscribe<sensor_msgs::JointState>(
      "joint_states", 100,
      [&pub, &units, &bench, rad_per_count](const sensor_msgs::JointState::ConstPtr& js) {
        const double t = now();
        const double t_wall = wallNow();
        const std::uint64_t k =
            static_cast<std::uint64_t>(std::llround(js->position[0] / rad_per_count));
        walker_msgs::HipTorque cmd;
        cmd.header.stamp = js->header.stamp;
        const std::int16_t ma = currentFor(k);
        cmd.torque_nm = units.hipTorqueNm(ma);
        {
          std::lock_guard<std::mutex> lock(bench.m);
          ++bench.joint_states;
          if (bench.measuring) {
            bench.state_latency.add(t - bench.sent_at[k & 0xFFFF]);
            bench.to_driver.add(js->header.stamp.toSec() - bench.sent_at_wall[k & 0xFFFF]);
            bench.from_driver.add(t_wall - js->header.stamp.toSec());
          }
          bench.published.emplace_back(ma, now());
          ++bench.commands_published;
        }
        pub.publish(cmd);
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
}

// The fake device stands in for the robot's microcontroller, not for a process of the host:
// its threads run at normal priority in every run (a SCHED_FIFO writer would hold the CPU the
// pty's kernel worker and the driver's wake-up need).
void runAsDevice(void (Bench::*part)(), Bench* b) {
  sched_param normal{};
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
  (b->*part)();
}

// Until the driver is enabled and commands arrive (20 s at most).
bool waitUntilForwarding(Bench& bench) {
  const double ready_deadline = now() + 20.0;
  bool ready = false;
  while (now() < ready_deadline) {
    {
      std::lock_guard<std::mutex> lock(bench.m);
      std::lock_guard<std::mutex> dlock(bench.device_mutex);
      ready = bench.device.enabled() && bench.commands_matched > 100;
    }
    if (ready) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return ready;
}

// The measurement window: the counters at its start, its length and the driver's CPU times.
struct Window {
  std::uint64_t states0 = 0, js0 = 0, cmd0 = 0;
  double u0 = 0, s0 = 0, u1 = 0, s1 = 0;
  double wall = 0;
};

Window measureWindow(Bench& bench, pid_t driver, double duration) {
  Window w;
  {
    std::lock_guard<std::mutex> lock(bench.m);
    bench.state_latency.clear();
    bench.command_latency.clear();
    bench.to_driver.clear();
    bench.from_driver.clear();
    bench.unmatched = 0;
    w.states0 = bench.states_written;
    w.js0 = bench.joint_states;
    w.cmd0 = bench.commands_matched;
    bench.measuring = true;
  }
  cpuSeconds(driver, &w.u0, &w.s0);
  const double w0 = now();
  std::this_thread::sleep_for(std::chrono::duration<double>(duration));  // the measurement
  cpuSeconds(driver, &w.u1, &w.s1);
  w.wall = now() - w0;
  bench.measuring = false;
  return w;
}

// The latencies' lines; whether the goal (p99 < 1 ms each) is met. Call with bench.m held.
bool printLatencies(const Bench& bench, const Window& w, int realtime_priority) {
  const LatencyWindow::Summary st = bench.state_latency.summary();
  const LatencyWindow::Summary cm = bench.command_latency.summary();
  const std::uint64_t states = bench.states_written - w.states0;
  const std::uint64_t js = bench.joint_states - w.js0;
  const std::uint64_t cmds = bench.commands_matched - w.cmd0;
  double load[3] = {0, 0, 0};
  getloadavg(load, 3);
  std::printf(
      "walker_driver_latency_bench: 1 kHz State frames over a pseudo-terminal for %.1f s, "
      "%s (load average %.2f on %ld cores)\n",
      w.wall,
      realtime_priority > 0 ? ("SCHED_FIFO " + std::to_string(realtime_priority) +
                               " (the driver process and the stand-in controller)")
                                  .c_str()
                            : "normal scheduling",
      load[0], sysconf(_SC_NPROCESSORS_ONLN));
  std::printf(
      "  device -> /joint_states   p50 %.3f ms  p99 %.3f ms  max %.3f ms  mean %.3f ms  "
      "(%zu samples; %llu frames written, %llu joint states)\n",
      st.p50 * 1e3, st.p99 * 1e3, st.max * 1e3, st.mean * 1e3, st.count,
      static_cast<unsigned long long>(states), static_cast<unsigned long long>(js));
  const LatencyWindow::Summary a = bench.to_driver.summary();
  const LatencyWindow::Summary b = bench.from_driver.summary();
  std::printf(
      "    of which: pty + the driver's wake-up, to its read p50 %.3f ms p99 %.3f ms; "
      "decode + publish + TCPROS p50 %.3f ms p99 %.3f ms\n",
      a.p50 * 1e3, a.p99 * 1e3, b.p50 * 1e3, b.p99 * 1e3);
  std::printf(
      "  command -> device         p50 %.3f ms  p99 %.3f ms  max %.3f ms  mean %.3f ms  "
      "(%zu samples; %llu commands matched, %llu unmatched)\n",
      cm.p50 * 1e3, cm.p99 * 1e3, cm.max * 1e3, cm.mean * 1e3, cm.count,
      static_cast<unsigned long long>(cmds), static_cast<unsigned long long>(bench.unmatched));
  return st.p99 < 1e-3 && cm.p99 < 1e-3;
}

// The driver's CPU, the device's counters and the goal's line. Call with bench.m held.
void printCpuDeviceAndGoal(Bench& bench, const Window& w, bool met) {
  const double cpu = 100.0 * ((w.u1 - w.u0) + (w.s1 - w.s0)) / w.wall;
  std::printf("  driver CPU                %.1f %% of one core (user %.1f %%, system %.1f %%)\n",
              cpu, 100.0 * (w.u1 - w.u0) / w.wall, 100.0 * (w.s1 - w.s0) / w.wall);
  {
    std::lock_guard<std::mutex> dlock(bench.device_mutex);
    const walker_emulator::DeviceCounters& dc = bench.device.counters();
    std::printf(
        "  device                    %s at the end; %llu TorqueCommands, %llu Heartbeats, "
        "%llu Enables received, %llu watchdog trips\n",
        bench.device.enabled() ? "enabled" : "NOT enabled",
        static_cast<unsigned long long>(dc.torque_commands),
        static_cast<unsigned long long>(dc.heartbeats), static_cast<unsigned long long>(dc.enables),
        static_cast<unsigned long long>(dc.watchdog_trips));
  }
  std::printf("  goal p99 < 1 ms each: %s\n", met ? "met" : "NOT met");
}

// The temporary directory goes, unless the run failed or --keep-logs asks to keep it.
void removeOrShowLogs(const std::string& tmp, bool failed) {
  if (!failed && !keep_logs) {
    std::system(("rm -rf '" + tmp + "'").c_str());
  } else {
    std::printf("  logs: %s\n", tmp.c_str());
  }
}

}  // namespace

int measure(int argc, char** argv, double duration, double warmup, int realtime_priority) {
  char tmpl[] = "/tmp/walker_driver_bench_XXXXXX";
  const std::string tmp = mkdtemp(tmpl);
  const pid_t master = startMaster(tmp);
  Bench bench;
  std::string error;
  if (!bench.pty.open(&error)) {
    std::fprintf(stderr, "bench: %s\n", error.c_str());
    stopChild(master);
    return 1;
  }
  if (realtime_priority > 0 && !scheduleRealtime(realtime_priority)) {
    stopChild(master);
    return 1;
  }
  const pid_t driver = startDriver(bench.pty.slavePath(), tmp);
  ros::init(argc, argv, "walker_driver_latency_bench", ros::init_options::NoSigintHandler);
  if (!masterAndDriverStarted(driver, tmp)) {
    stopChild(driver);
    stopChild(master);
    return 1;
  }
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<walker_msgs::HipTorque>("walker/hip_torque", 100);
  const protocol::DeviceUnits units;
  // The state callback runs inline on roscpp's poll thread, as walker_control's does.
  walker_ros_utils::InlineCallbackQueue inline_queue;
  ros::NodeHandle state_nh;
  state_nh.setCallbackQueue(&inline_queue);
  ros::Subscriber sub = answerJointStates(state_nh, pub, units, bench);
  ros::AsyncSpinner spinner(1);
  spinner.start();

  bench.t0 = now();
  std::thread writer(runAsDevice, &Bench::writer, &bench);
  std::thread reader(runAsDevice, &Bench::reader, &bench);
  int rc = 0;
  if (!waitUntilForwarding(bench)) {
    std::fprintf(stderr, "bench: the driver never enabled or forwarded commands (logs in %s)\n",
                 tmp.c_str());
    rc = 1;
  } else {
    std::this_thread::sleep_for(std::chrono::duration<double>(warmup));  // `warmup` more seconds
    const Window w = measureWindow(bench, driver, duration);
    std::lock_guard<std::mutex> lock(bench.m);
    const bool met = printLatencies(bench, w, realtime_priority);
    printCpuDeviceAndGoal(bench, w, met);
  }
  bench.running = false;
  writer.join();
  reader.join();
  spinner.stop();
  sub.shutdown();
  pub.shutdown();
  stopChild(driver);
  ros::shutdown();
  stopChild(master);
  removeOrShowLogs(tmp, rc != 0);
  return rc;
}
