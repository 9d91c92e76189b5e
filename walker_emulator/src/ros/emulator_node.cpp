// walker_emulator: the robot as a serial device, for the tests and for people without the
// hardware. It opens a pseudo-terminal (its slave path is printed, set as ~port and published
// latched on ~port; ~link makes a symlink to it), speaks the device side of the protocol
// (DeviceLogic: Acks, the 20 ms watchdog, the current limit), and runs walker_sim's core on the
// URDF's robot in real time at a fixed step, with the hip torque held from the applied current
// (torque constant, the motor's peak torque, the gear), quantised encoders, configurable latency
// and noise, and fault injection (corrupt or drop bytes at a rate, stall, disconnect and come
// back, a broken motor encoder: ~set_encoder_fault). ~reset and auto_reset carry the walker back
// to its start over reset_duration (EmulatedRobot::carryBack: its encoders move, they do not
// jump, which the driver would take for a broken encoder). Its ground truth goes to ~ground_truth
// (walker_msgs/WalkerState), ~gait_event and TF (world -> base_link), filled by walker_sim's
// message library (walker_sim_ros_messages: the simulator's own messages); the driver never uses
// them. The pseudo-terminal is waited on, read and reopened by SerialLink
// (walker_driver/serial_link.h), the driver's own link; the parameters are read by
// emulator_options.cpp.
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/TransformStamped.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/transform_broadcaster.h>
#include <unistd.h>
#include <walker_msgs/GaitEvent.h>
#include <walker_msgs/WalkerState.h>
#include <walker_ros_utils/master_watch.h>
#include <walker_ros_utils/param_checks.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

#include "emulator_options.h"
#include "walker_driver/serial_link.h"
#include "walker_emulator/device_logic.h"
#include "walker_emulator/emulated_robot.h"
#include "walker_sim/ros/ros_messages.h"
#include "walker_sim/ros/world_geometry.h"

namespace walker_emulator {

using walker_driver::PseudoTerminalEnd;
using walker_driver::SerialLink;

namespace {

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// A failed opening of the pseudo-terminal is tried again this much later.
constexpr double kReopenRetryS = 0.5;
// ~set_encoder_fault: what the broken motor encoder reads (-2^31).
constexpr std::int32_t kBrokenEncoderCounts = std::numeric_limits<std::int32_t>::min();

}  // namespace

class EmulatorNode {
 public:
  EmulatorNode(ros::NodeHandle nh, ros::NodeHandle pnh, const EmulatorOptions& options,
               const walker_sim::WalkerParameters& parameters)
      : nh_(nh),
        pnh_(pnh),
        options_(options),
        robot_(parameters, options.robot),
        world_(robot_.model()),
        device_(options.device),
        pty_end_(options.link),
        link_(&pty_end_, kReopenRetryS),
        rng_(options.robot.seed + 17u),
        updater_(nh, pnh) {}

  ~EmulatorNode() { stop(); }

  bool start(std::string* error) {
    port_pub_ = pnh_.advertise<std_msgs::String>("port", 1, true);
    truth_pub_ = pnh_.advertise<walker_msgs::WalkerState>("ground_truth", 100);
    event_pub_ = pnh_.advertise<walker_msgs::GaitEvent>("gait_event", 100);
    robot_.simulator().onEvent([this](const walker_sim::GaitEventRecord& r) { publishEvent(r); });
    if (!link_.open(steadyNow(), error)) {
      return false;
    }
    onLinkOpened();
    advertiseServices();
    updater_.setHardwareID("walker emulator");
    updater_.add("device", this, &EmulatorNode::diagnose);
    diag_timer_ = nh_.createSteadyTimer(
        ros::WallDuration(0.1), [this](const ros::SteadyTimerEvent&) { updater_.update(); });
    held_ = options_.hold_until_enabled;
    running_ = true;
    loop_ = std::thread([this] { run(); });
    return true;
  }

  void stop() {
    if (running_.exchange(false)) {
      loop_.join();
    }
    link_.close();
    if (!options_.link.empty()) {
      ::unlink(options_.link.c_str());
    }
  }

 private:
  struct Delayed {
    double release_s;
    std::vector<std::uint8_t> bytes;
  };

  void advertiseServices() {
    services_.push_back(
        pnh_.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
            "disconnect", [this](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
              request_disconnect_ = true;
              res.success = true;
              res.message = "closing the pseudo-terminal for " +
                            std::to_string(options_.disconnect_duration_s) + " s";
              return true;
            }));
    services_.push_back(
        pnh_.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
            "stall", [this](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
              request_stall_ = true;
              res.success = true;
              res.message =
                  "stalling the link for " + std::to_string(options_.stall_duration_s) + " s";
              return true;
            }));
    services_.push_back(
        pnh_.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
            "reset", [this](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
              request_reset_ = true;
              res.success = true;
              res.message = "the walker starts again from its initial state";
              return true;
            }));
    services_.push_back(
        pnh_.advertiseService<std_srvs::SetBool::Request, std_srvs::SetBool::Response>(
            "set_estop", [this](std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
              request_estop_ = req.data ? 1 : 0;
              res.success = true;
              res.message = req.data ? "e-stop circuit open" : "e-stop circuit closed";
              return true;
            }));
    services_.push_back(
        pnh_.advertiseService<std_srvs::SetBool::Request, std_srvs::SetBool::Response>(
            "set_encoder_fault",
            [this](std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
              request_encoder_fault_ = req.data ? 1 : 0;
              res.success = true;
              res.message = req.data ? "the motor encoder reads -2^31 counts from the next State"
                                     : "the motor encoder reads the hip again";
              return true;
            }));
    services_.push_back(
        pnh_.advertiseService<std_srvs::SetBool::Request, std_srvs::SetBool::Response>(
            "set_amplifier_alarm",
            [this](std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
              request_alarm_ = req.data ? 1 : 0;
              res.success = true;
              res.message = req.data ? "amplifier alarm active" : "amplifier alarm cleared";
              return true;
            }));
  }

  // A new pseudo-terminal (at the start, or after ~disconnect): the device starts afresh on it.
  void onLinkOpened() {
    device_.onLinkReset();
    link_up_ = true;
    pnh_.setParam("port", pty_end_.slavePath());
    std_msgs::String m;
    m.data = options_.link.empty() ? pty_end_.slavePath() : options_.link;
    port_pub_.publish(m);
    ROS_INFO("walker_emulator: device on %s%s", pty_end_.slavePath().c_str(),
             options_.link.empty() ? "" : (" (link " + options_.link + ")").c_str());
  }

  bool injectFaults(bool to_host) const {
    return options_.fault_direction == FaultDirection::kBoth ||
           (to_host ? options_.fault_direction == FaultDirection::kToHost
                    : options_.fault_direction == FaultDirection::kToDevice);
  }

  // Corrupts or drops bytes at the configured rates (in place; returns the new size).
  std::size_t inject(std::uint8_t* data, std::size_t n, bool to_host) {
    if (!injectFaults(to_host) ||
        (options_.corrupt_byte_rate <= 0.0 && options_.drop_byte_rate <= 0.0)) {
      return n;
    }
    std::size_t w = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (options_.drop_byte_rate > 0.0 && uniform_(rng_) < options_.drop_byte_rate) {
        ++bytes_dropped_;
        continue;
      }
      std::uint8_t b = data[i];
      if (options_.corrupt_byte_rate > 0.0 && uniform_(rng_) < options_.corrupt_byte_rate) {
        b ^= static_cast<std::uint8_t>(1 + byte_(rng_) % 255);  // a different byte
        ++bytes_corrupted_;
      }
      data[w++] = b;
    }
    return w;
  }

  void writeToHost(std::uint8_t* data, std::size_t n, double now) {
    n = inject(data, n, true);
    if (n == 0) {
      return;
    }
    if (options_.state_latency_s > 0.0) {
      to_host_.push_back(
          {now + options_.state_latency_s, std::vector<std::uint8_t>(data, data + n)});
      return;
    }
    rawWrite(data, n);
  }

  void rawWrite(const std::uint8_t* data, std::size_t n) {
    if (!link_.isOpen() || stalled_) {
      return;
    }
    std::string unused;  // the device's end is never lost (PseudoTerminalEnd)
    const long w = pty_end_.write(data, n, &unused);
    if (w < static_cast<long>(n)) {
      ++bytes_unsent_;  // nobody reads the slave: its buffer is full
    }
  }

  std::uint32_t deviceUs(double now) const {
    return static_cast<std::uint32_t>(static_cast<std::uint64_t>((now - t0_) * 1e6));
  }

  void advancePhysics(double now) {
    if (!held_) {
      robot_.advanceTo(now - t0_, device_.appliedCurrentMa());
    }
  }

  void fromHost(std::uint8_t* data, std::size_t n, double now) {
    // The physics up to the instant the bytes arrived, with the current applied until then.
    advancePhysics(now);
    device_.onBytes(data, n, deviceUs(now), [this, now](const protocol::Frame& f) {
      if (held_ && !robot_.carrying(now - t0_) && device_.enabled() &&
          f.type() == protocol::FrameType::kTorqueCommand) {
        held_ = false;  // the operator lets go: the walk starts now
        robot_.reset(now - t0_);
        ROS_INFO("walker_emulator: enabled and commanded: the walker is released");
      }
    });
    // The zero current the host sends on the broken encoder's first frame, timed at the device.
    if (encoder_fault_sent_s_ >= 0.0 && encoder_fault_zero_after_s_ < 0.0 &&
        device_.appliedCurrentMa() == 0) {
      encoder_fault_zero_after_s_ = now - encoder_fault_sent_s_;
    }
    std::uint8_t acks[DeviceLogic::kAckQueue * protocol::kMaxWireFrameSize + 1];
    const std::size_t k = device_.takeAcks(acks, sizeof(acks));
    if (k > 0) {
      writeToHost(acks, k, now);
    }
  }

  void handleRequests(double now) {
    if (request_disconnect_.exchange(false) && link_.isOpen()) {
      link_.closeFor(now, options_.disconnect_duration_s);
      link_up_ = false;
      if (!options_.link.empty()) {
        ::unlink(options_.link.c_str());
      }
      ++disconnects_;
      ROS_WARN("walker_emulator: disconnected (pseudo-terminal closed) for %.2f s",
               options_.disconnect_duration_s);
    }
    if (request_stall_.exchange(false)) {
      stalled_ = true;
      stall_until_ = now + options_.stall_duration_s;
      ++stalls_;
      ROS_WARN("walker_emulator: link stalled for %.2f s", options_.stall_duration_s);
    }
    if (request_reset_.exchange(false)) {
      putBack(now, false);
      ROS_INFO("walker_emulator: carried back to the initial state over %.2f s",
               options_.reset_duration_s);
    }
    const int encoder_fault = request_encoder_fault_.exchange(-1);
    if (encoder_fault >= 0) {
      encoder_fault_ = encoder_fault == 1;
      encoder_fault_flag_ = encoder_fault_;
      if (encoder_fault_) {
        encoder_fault_sent_s_ = -1.0;  // timed from its first State frame
        encoder_fault_zero_after_s_ = -1.0;
        encoder_fault_frames_with_current_ = 0;
      }
      ROS_WARN("walker_emulator: the motor encoder %s",
               encoder_fault_ ? "is broken: it reads -2^31 counts" : "reads the hip again");
    }
    const int estop = request_estop_.exchange(-1);
    if (estop >= 0) {
      device_.setEstop(estop == 1);
    }
    const int alarm = request_alarm_.exchange(-1);
    if (alarm >= 0) {
      device_.setFaultCause(protocol::fault::kAmplifierAlarm, alarm == 1);
    }
    reopenIfDue(now);
    if (stalled_ && now >= stall_until_) {
      stalled_ = false;
      ROS_INFO("walker_emulator: link stall over");
    }
  }

  // After ~disconnect: a new pseudo-terminal when disconnect_duration is over (a failed try
  // again every kReopenRetryS).
  void reopenIfDue(double now) {
    std::string error;
    switch (link_.openIfDue(now, &error)) {
      case SerialLink::Opening::kOpened:
        onLinkOpened();
        break;
      case SerialLink::Opening::kFailed:
        ROS_ERROR_THROTTLE(1.0, "walker_emulator: cannot reopen the pseudo-terminal: %s",
                           error.c_str());
        break;
      case SerialLink::Opening::kNone:
        break;
    }
  }

  void run() {
    const double tick = 1.0 / options_.state_rate_hz;
    t0_ = steadyNow();
    std::uint64_t k = 0;  // ticks done
    double next_tick = t0_ + tick;
    while (running_) {
      double now = steadyNow();
      handleRequests(now);
      double wake = next_tick;
      if (!to_host_.empty()) wake = std::min(wake, to_host_.front().release_s);
      if (!to_device_.empty()) wake = std::min(wake, to_device_.front().release_s);
      const SerialLink::Events events = link_.wait(now, wake, 0.01, !stalled_);
      now = steadyNow();
      if (events.readable) {
        readFromHost(now);
      }
      releaseDelayed(now);
      if (now < next_tick) {
        continue;
      }
      stateTick(now, ++k);
      next_tick += tick;
      if (now - next_tick > 0.05) {  // far behind (the machine is busy): skip, do not race
        const double skipped = std::floor((now - next_tick) / tick);
        late_ticks_ += static_cast<std::uint64_t>(skipped);
        next_tick += skipped * tick;
      }
    }
  }

  // The host's bytes, through the fault injection, to the device now or after command_latency.
  void readFromHost(double now) {
    std::string unused;  // the device's end is never lost (PseudoTerminalEnd)
    link_.readAll(
        now,
        [this, now](std::uint8_t* data, std::size_t n) {
          bytes_from_host_ += static_cast<std::uint64_t>(n);
          last_host_bytes_s_ = now;
          const std::size_t m = inject(data, n, false);
          if (options_.command_latency_s > 0.0) {
            to_device_.push_back(
                {now + options_.command_latency_s, std::vector<std::uint8_t>(data, data + m)});
          } else if (m > 0) {
            fromHost(data, m, now);
          }
        },
        &unused);
  }

  // The bytes whose latency is over, both ways.
  void releaseDelayed(double now) {
    while (!to_device_.empty() && to_device_.front().release_s <= now) {
      Delayed d = std::move(to_device_.front());
      to_device_.pop_front();
      fromHost(d.bytes.data(), d.bytes.size(), now);
    }
    while (!to_host_.empty() && to_host_.front().release_s <= now) {
      rawWrite(to_host_.front().bytes.data(), to_host_.front().bytes.size());
      to_host_.pop_front();
    }
  }

  // ~reset (after_fall: auto_reset): the walker carried back to its start over reset_duration
  // (EmulatedRobot::carryBack: nothing integrates meanwhile); then held as hold_until_enabled
  // says (released by a TorqueCommand after the carry), or walking from its start.
  void putBack(double now, bool after_fall) {
    robot_.carryBack(now - t0_, options_.reset_duration_s);
    held_ = options_.hold_until_enabled && !(after_fall && device_.enabled());
    fell_at_ = -1.0;
  }

  // A state tick (the k-th): watchdog, physics to now, sample, send, ground truth.
  void stateTick(double now, std::uint64_t k) {
    const std::uint32_t now_us = deviceUs(now);
    advancePhysics(now);
    device_.tick(now_us);
    if (link_.isOpen() && !stalled_) {
      std::uint8_t frame[2 * protocol::kMaxWireFrameSize];
      DeviceSample sample = robot_.sample(device_.appliedCurrentMa(), now - t0_);
      if (encoder_fault_) {
        sample.motor_counts = kBrokenEncoderCounts;
      }
      const std::size_t n = device_.makeState(now_us, sample, frame, sizeof(frame));
      writeToHost(frame, n, now);
      trackEncoderFault(now);
    }
    if (k % static_cast<std::uint64_t>(options_.ground_truth_decimation) == 0) {
      publishTruth();
    }
    if (options_.tf_rate_hz > 0.0 && now - last_tf_s_ >= 1.0 / options_.tf_rate_hz) {
      last_tf_s_ = now;
      publishTf();
    }
    checkFall(now);
    held_flag_ = held_;
  }

  // The broken encoder's first frame (time, the current then) and the frames after it that
  // still carry a current: the driver must zero it before the next one.
  void trackEncoderFault(double now) {
    if (!encoder_fault_) {
      return;
    }
    if (encoder_fault_sent_s_ < 0.0) {
      encoder_fault_sent_s_ = now;
      encoder_fault_current_ma_ = device_.appliedCurrentMa();
    } else if (encoder_fault_zero_after_s_ < 0.0 && device_.appliedCurrentMa() != 0) {
      ++encoder_fault_frames_with_current_;
    }
  }

  void checkFall(double now) {
    if (!robot_.fallen()) {
      return;
    }
    if (fell_at_ < 0.0) {
      fell_at_ = now;
      ++falls_;
      ROS_WARN("walker_emulator: the walker stopped (%s) at t = %.2f s after %d steps%s",
               walker_sim::eventName(robot_.simulator().stopReason()), robot_.timeS(),
               robot_.state().step_index,
               options_.auto_reset ? "; it starts again" : "; ~reset starts it again");
    }
    if (options_.auto_reset && now - fell_at_ >= options_.auto_reset_delay_s) {
      putBack(now, true);
    }
  }

  // The ROS time of the robot's instant t_s (its time runs as the steady clock from t0_ while it
  // walks): an event is stamped with its own instant, not with the (possibly late) tick whose
  // physics found it.
  ros::Time stampOf(double t_s) const {
    const double ago_s = std::max(0.0, steadyNow() - (t0_ + t_s));
    return ros::Time::now() - ros::Duration(ago_s);
  }

  void publishTruth() {
    walker_msgs::WalkerState msg;
    msg.header.stamp = ros::Time::now();  // the physics has just been advanced to now
    msg.header.frame_id = options_.world_frame;
    // The hip torque applied now (the device's current, held by the simulator's torque source).
    walker_sim::fillWalkerState(robot_.model(), world_, robot_.state(), robot_.simulator().extras(),
                                &msg);
    truth_pub_.publish(msg);
  }

  void publishTf() {
    geometry_msgs::TransformStamped t;
    t.header.stamp = ros::Time::now();
    t.header.frame_id = options_.world_frame;
    t.child_frame_id = options_.base_frame;
    t.transform = walker_sim::toTransform(world_.basePose(robot_.state()));
    tf_.sendTransform(t);
  }

  void publishEvent(const walker_sim::GaitEventRecord& r) {
    walker_msgs::GaitEvent msg;
    msg.header.stamp = stampOf(r.time_s);
    msg.header.frame_id = options_.world_frame;
    walker_sim::fillGaitEvent(r, &msg);
    if (r.type == walker_sim::EventType::kHeelStrike) {
      ++heel_strikes_;
    }
    event_pub_.publish(msg);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& st) {
    using diagnostic_msgs::DiagnosticStatus;
    // Read without the loop's lock: these are counters and flags for people, not for control.
    const double now = steadyNow();
    const bool host_active = now - last_host_bytes_s_ < 0.1;
    if (!link_up_) {
      st.summary(DiagnosticStatus::WARN, "disconnected (fault injection)");
    } else if (stalled_) {
      st.summary(DiagnosticStatus::WARN, "link stalled (fault injection)");
    } else if (!host_active) {
      st.summary(DiagnosticStatus::WARN, "no host frames");
    } else if (encoder_fault_flag_) {
      st.summary(DiagnosticStatus::WARN, "the motor encoder reads -2^31 (fault injection)");
    } else if (held_flag_) {
      st.summary(DiagnosticStatus::OK, "holding the walker until enabled and commanded");
    } else {
      st.summary(DiagnosticStatus::OK, "running");
    }
    st.add("port", options_.link.empty() ? std::string("(no link)") : options_.link);
    st.add("state rate (Hz)", options_.state_rate_hz);
    st.add("heel strikes", heel_strikes_.load());
    st.add("falls", falls_.load());
    st.add("late ticks skipped", late_ticks_.load());
    st.add("bytes from host", bytes_from_host_.load());
    st.add("bytes corrupted (injected)", bytes_corrupted_.load());
    st.add("bytes dropped (injected)", bytes_dropped_.load());
    st.add("bytes not sent (host not reading)", bytes_unsent_.load());
    st.add("disconnects (injected)", disconnects_.load());
    st.add("stalls (injected)", stalls_.load());
    st.add("encoder fault (injected)", encoder_fault_flag_.load());
    st.add("encoder fault: current at its first frame (mA)", encoder_fault_current_ma_.load());
    st.add(
        "encoder fault: zero current received after (ms)",
        encoder_fault_zero_after_s_.load() < 0.0 ? -1.0 : encoder_fault_zero_after_s_.load() * 1e3);
    st.add("encoder fault: frames after it with a current",
           encoder_fault_frames_with_current_.load());
  }

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  EmulatorOptions options_;
  EmulatedRobot robot_;              // loop thread
  walker_sim::WorldGeometry world_;  // on robot_'s model
  DeviceLogic device_;               // loop thread
  PseudoTerminalEnd pty_end_;        // loop thread, through link_
  SerialLink link_;                  // loop thread
  std::mt19937 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::uniform_int_distribution<int> byte_{0, 254};
  diagnostic_updater::Updater updater_;
  tf2_ros::TransformBroadcaster tf_;
  ros::Publisher port_pub_, truth_pub_, event_pub_;
  std::vector<ros::ServiceServer> services_;
  ros::SteadyTimer diag_timer_;
  std::thread loop_;
  std::atomic<bool> running_{false};
  std::atomic<bool> request_disconnect_{false}, request_stall_{false}, request_reset_{false};
  std::atomic<int> request_estop_{-1}, request_alarm_{-1}, request_encoder_fault_{-1};
  std::atomic<bool> stalled_{false};
  std::atomic<bool> link_up_{false};
  bool held_ = true;  // loop thread
  std::atomic<bool> held_flag_{true};
  bool encoder_fault_ = false;  // loop thread: the motor encoder reads -2^31
  std::atomic<bool> encoder_fault_flag_{false};
  // The broken encoder's first State frame (steady time; -1: none yet), the current the device
  // applied then, how long after it the device's current was zero (-1: not yet), and the frames
  // sent meanwhile with a current (loop thread; read by the diagnostics).
  std::atomic<double> encoder_fault_sent_s_{-1.0};
  std::atomic<int> encoder_fault_current_ma_{0};
  std::atomic<double> encoder_fault_zero_after_s_{-1.0};
  std::atomic<std::uint64_t> encoder_fault_frames_with_current_{0};
  double stall_until_ = 0.0;
  double t0_ = 0.0;
  double last_tf_s_ = 0.0;
  double fell_at_ = -1.0;
  std::atomic<double> last_host_bytes_s_{0.0};
  std::deque<Delayed> to_host_, to_device_;
  std::atomic<std::uint64_t> heel_strikes_{0}, falls_{0}, late_ticks_{0}, bytes_from_host_{0},
      bytes_corrupted_{0}, bytes_dropped_{0}, bytes_unsent_{0}, disconnects_{0}, stalls_{0};
};

}  // namespace walker_emulator

int main(int argc, char** argv) {
  ros::init(argc, argv, "walker_emulator");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  walker_emulator::EmulatorOptions options;
  walker_sim::WalkerParameters parameters = walker_sim::WalkerParameters::paperUniform();
  std::string error;
  if (!walker_emulator::loadEmulatorOptions(pnh, &options, &parameters, &error)) {
    ROS_FATAL("%s", walker_ros_utils::notStartingBecause("walker_emulator", error).c_str());
    return 1;
  }
  try {
    walker_emulator::EmulatorNode node(nh, pnh, options, parameters);
    if (!node.start(&error)) {
      ROS_FATAL("walker_emulator: %s", error.c_str());
      return 1;
    }
    walker_ros_utils::MasterWatch::instance();  // reports a lost master, registers again
    ros::spin();
    node.stop();
  } catch (const std::exception& e) {
    ROS_FATAL("walker_emulator: %s", e.what());
    return 1;
  }
  return 0;
}
