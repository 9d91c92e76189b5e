// walker_ros_utils/master_watch.h: one watch per process over its ROS master (header-only,
// roscpp 1.15). roscpp neither reports a master that is gone nor registers again with one that
// was restarted: the topics already connected keep flowing, but nothing new can connect (a
// restarted master knows no publisher, subscriber or service of this process). The watch:
//   - asks the master for its pid every second (getPid, what ros::master::check() asks, on a
//     thread of its own, so no callback queue of the node waits for it);
//   - when the master does not answer: ROS_ERROR once, "<node>: the ROS master at <uri> is
//     gone: ...", and reachable() is false;
//   - when it answers again, or answers with another pid (restarted between two checks):
//     registers every publication, subscription and service of this process with it again
//     (registerPublisher / registerSubscriber / registerService with this process's XML-RPC URI;
//     topics and types from the node's own slave API, getPublications / getSubscriptions), hands
//     each subscription the master's publishers plus those it is still connected to (as the
//     master's publisherUpdate would), and logs "<node>: re-registered with the restarted master".
// Services come from the master's getSystemState (roscpp has no public list of a node's
// services), read by every instance() call and at every check while the master is up: a service
// advertised later than the last instance() call and less than a second before the master went
// away is not registered again.
// Parameters live in the master and die with it; the nodes read theirs at start, so they go on,
// but the restarted master has none of them (nor robot_description): a node started after the
// restart needs them set again (restart the launch).
//
// Use: walker_ros_utils::MasterWatch::instance(); once the node or nodelet has advertised its
// services (in onInit / after start). Every nodelet of a manager shares the process's node name
// and so one watch: the first call starts it, every call reads the services the master lists.
#pragma once

#include <ros/connection_manager.h>
#include <ros/master.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <ros/xmlrpc_manager.h>
#include <xmlrpcpp/XmlRpcClient.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace walker_ros_utils {

class MasterWatch {
 public:
  // The process's watch, started by the first call (a function-local static of an inline
  // function: one object in the process, whichever library calls it). Every call reads this
  // process's services from the master (the caller has just advertised its own).
  static MasterWatch& instance() {
    static MasterWatch watch(std::chrono::milliseconds(1000));
    const int services = watch.readServices();
    if (services >= 0)
      ROS_INFO(
          "%s: watching the ROS master at %s (%d services of this process to register again "
          "with a restarted master)",
          me().c_str(), ros::master::getURI().c_str(), services);
    else
      ROS_INFO("%s: watching the ROS master at %s (its services not read: the master is away)",
               me().c_str(), ros::master::getURI().c_str());
    return watch;
  }

  MasterWatch(const MasterWatch&) = delete;
  MasterWatch& operator=(const MasterWatch&) = delete;
  ~MasterWatch() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

  // false from the check that found the master gone until the registrations are back.
  bool reachable() const { return reachable_.load(); }
  std::uint64_t losses() const { return losses_.load(); }
  std::uint64_t reRegistrations() const { return re_registrations_.load(); }
  // For diagnostics: "reachable" or "gone: ...".
  std::string describe() const {
    return reachable() ? "reachable"
                       : "gone: topics already connected keep flowing, nothing new can connect";
  }

 private:
  using Value = XmlRpc::XmlRpcValue;

  explicit MasterWatch(std::chrono::milliseconds period) : period_(period) {
    thread_ = std::thread([this] { run(); });
  }

  void run() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_ && !ros::isShuttingDown()) {
      lock.unlock();
      check();
      lock.lock();
      wake_.wait_for(lock, period_, [this] { return stop_; });
    }
  }

  static std::string me() { return ros::this_node::getName(); }

  // A call of the master's API; false when it does not answer or refuses.
  static bool master(const std::string& method, const Value& args, Value* payload) {
    Value result;
    return ros::master::execute(method, args, result, *payload, false);
  }

  // A call of this process's own slave API (served by roscpp's XML-RPC thread, not this one).
  static bool self(const std::string& method, const Value& args, Value* payload) {
    std::string host;
    std::uint32_t port = 0;
    if (!ros::network::splitURI(ros::XMLRPCManager::instance()->getServerURI(), host, port))
      return false;
    XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
    Value result;
    const bool ok = client.execute(method.c_str(), args, result) && !client.isFault() &&
                    result.getType() == Value::TypeArray && result.size() == 3 &&
                    result[0].getType() == Value::TypeInt && static_cast<int>(result[0]) == 1;
    client.close();
    if (ok) *payload = result[2];
    return ok;
  }

  static std::vector<std::string> strings(Value& v) {
    std::vector<std::string> out;
    if (v.getType() != Value::TypeArray) return out;
    for (int i = 0; i < v.size(); ++i)
      if (v[i].getType() == Value::TypeString) out.push_back(static_cast<std::string>(v[i]));
    return out;
  }

  void check() {
    Value args, payload;
    args[0] = me();
    if (!master("getPid", args, &payload)) {
      if (reachable_.exchange(false)) {
        ++losses_;
        ROS_ERROR(
            "%s: the ROS master at %s is gone: topics already connected keep flowing, new "
            "connections and parameter changes cannot be made (re-registering when it is back)",
            me().c_str(), ros::master::getURI().c_str());
      }
      return;
    }
    const int pid = payload.getType() == Value::TypeInt ? static_cast<int>(payload) : 0;
    const bool restarted = master_pid_ != 0 && pid != master_pid_;
    if (reachable_ && !restarted) {
      master_pid_ = pid;
      readServices();
      return;
    }
    if (reachable_.exchange(false)) {  // restarted between two checks
      ++losses_;
      ROS_ERROR("%s: the ROS master at %s was restarted (pid %d, now %d)", me().c_str(),
                ros::master::getURI().c_str(), master_pid_, pid);
    }
    std::string summary;
    if (!reRegister(&summary)) return;  // again at the next check
    const bool same = pid == master_pid_;
    master_pid_ = pid;
    reachable_ = true;
    ++re_registrations_;
    if (same)  // it was unreachable, not restarted: it still has its parameters
      ROS_WARN("%s: the ROS master at %s is back (the same one, pid %d): registered again: %s",
               me().c_str(), ros::master::getURI().c_str(), pid, summary.c_str());
    else
      ROS_WARN(
          "%s: re-registered with the restarted master at %s: %s (the parameters set before it "
          "went away are gone with it)",
          me().c_str(), ros::master::getURI().c_str(), summary.c_str());
  }

  // This process's services, as the master lists them; their count (-1: not read). Only while
  // the master has this process's registrations (a restarted one that has not got them yet
  // would replace the list with a part of it).
  int readServices() {
    // Held across the call: of two reads (a node's instance() and the watch's thread), the one
    // that stores last asked last.
    std::lock_guard<std::mutex> lock(services_mutex_);
    if (!reachable_) return -1;
    Value args, state;
    args[0] = me();
    if (!master("getSystemState", args, &state) || state.getType() != Value::TypeArray ||
        state.size() != 3 || state[2].getType() != Value::TypeArray)
      return -1;
    std::vector<std::string> services;
    Value& list = state[2];
    for (int i = 0; i < list.size(); ++i) {
      if (list[i].getType() != Value::TypeArray || list[i].size() != 2 ||
          list[i][0].getType() != Value::TypeString)
        continue;
      const std::vector<std::string> providers = strings(list[i][1]);
      if (std::find(providers.begin(), providers.end(), me()) != providers.end())
        services.push_back(static_cast<std::string>(list[i][0]));
    }
    services_ = services;
    return static_cast<int>(services_.size());
  }

  // [[topic, type], ...] from this process's slave API.
  static bool topics(const std::string& method,
                     std::vector<std::pair<std::string, std::string>>* out) {
    Value args, list;
    args[0] = me();
    if (!self(method, args, &list) || list.getType() != Value::TypeArray) return false;
    for (int i = 0; i < list.size(); ++i)
      if (list[i].getType() == Value::TypeArray && list[i].size() == 2 &&
          list[i][0].getType() == Value::TypeString && list[i][1].getType() == Value::TypeString)
        out->emplace_back(static_cast<std::string>(list[i][0]),
                          static_cast<std::string>(list[i][1]));
    return true;
  }

  bool reRegister(std::string* summary) {
    const std::string api = ros::XMLRPCManager::instance()->getServerURI();
    std::vector<std::pair<std::string, std::string>> publications, subscriptions;
    if (!topics("getPublications", &publications) || !topics("getSubscriptions", &subscriptions)) {
      ROS_ERROR("%s: cannot list this node's topics through its own XML-RPC server at %s",
                me().c_str(), api.c_str());
      return false;
    }
    for (const auto& [topic, type] : publications) {
      Value args, subscribers;
      args[0] = me();
      args[1] = topic;
      args[2] = type;
      args[3] = api;
      if (!master("registerPublisher", args, &subscribers)) return false;
    }
    // The publishers each subscription is still connected to (its inbound links).
    Value bus;
    {
      Value args;
      args[0] = me();
      if (!self("getBusInfo", args, &bus) || bus.getType() != Value::TypeArray) bus = Value();
    }
    for (const auto& [topic, type] : subscriptions) {
      Value args, publishers;
      args[0] = me();
      args[1] = topic;
      args[2] = type;
      args[3] = api;
      if (!master("registerSubscriber", args, &publishers)) return false;
      std::vector<std::string> uris = strings(publishers);
      for (int i = 0; bus.getType() == Value::TypeArray && i < bus.size(); ++i) {
        Value& link = bus[i];
        if (link.getType() == Value::TypeArray && link.size() >= 5 &&
            link[1].getType() == Value::TypeString && link[2].getType() == Value::TypeString &&
            link[4].getType() == Value::TypeString && static_cast<std::string>(link[2]) == "i" &&
            static_cast<std::string>(link[4]) == topic) {
          const std::string uri = link[1];
          if (std::find(uris.begin(), uris.end(), uri) == uris.end()) uris.push_back(uri);
        }
      }
      // As the master's publisherUpdate: connects to the publishers it knows (a list without
      // the connected ones would drop them).
      Value update, ignored;
      update[0] = std::string("/master");
      update[1] = topic;
      update[2].setSize(static_cast<int>(uris.size()));
      for (std::size_t i = 0; i < uris.size(); ++i) update[2][static_cast<int>(i)] = uris[i];
      self("publisherUpdate", update, &ignored);
    }
    const std::string service_api =
        "rosrpc://" + ros::network::getHost() + ":" +
        std::to_string(ros::ConnectionManager::instance()->getTCPPort());
    std::vector<std::string> services;
    {
      std::lock_guard<std::mutex> lock(services_mutex_);
      services = services_;
    }
    for (const std::string& service : services) {
      Value args, ignored;
      args[0] = me();
      args[1] = service;
      args[2] = service_api;
      args[3] = api;
      if (!master("registerService", args, &ignored)) return false;
    }
    *summary = std::to_string(publications.size()) + " publications, " +
               std::to_string(subscriptions.size()) + " subscriptions, " +
               std::to_string(services.size()) + " services";
    return true;
  }

  const std::chrono::milliseconds period_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::atomic<bool> reachable_{true};
  std::atomic<std::uint64_t> losses_{0}, re_registrations_{0};
  int master_pid_ = 0;  // the watch's thread only
  std::mutex services_mutex_;
  std::vector<std::string> services_;
  std::thread thread_;
};

}  // namespace walker_ros_utils
