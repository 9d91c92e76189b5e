// walker_ros_utils/guarded_subscriber.h: a subscription that connects only to the publishers it
// accepts, reads each on a connection and a thread of its own, and checks every message's bytes
// before it is built (roscpp 1.15).
//
// A ros::Subscriber connects to every publisher the master lists (or that a publisherUpdate names),
// reads them all on roscpp's one poll thread (which keeps reading a connection while it has bytes),
// and roscpp's deserialiser allocates what the counts on the wire claim. So any node could drive a
// subscriber, starve its accepted source's connection, or make it allocate gigabytes with a message
// of a few dozen bytes. Here:
//   - Only the publishers whose node names are accepted (`sources`; empty: every publisher) are
//     ever connected. A thread asks the master who publishes the topic (getSystemState, shared by
//     the process's guarded subscriptions; lookupNode once per publisher), every `poll_period_s`
//     until a publisher is connected and while they change, then every `settled_poll_period_s`;
//     neither the master's publisherUpdate nor a forged one reaches this subscription.
//   - Each accepted remote publisher is read over TCPROS by a thread of its own: the message's
//     length prefix is checked against `limits.max_message_bytes` before a byte of the body is
//     stored (a longer message is read through a small buffer and discarded, counted), so a
//     publisher can neither make it allocate nor hold up another publisher's connection. A
//     publisher in this same process (a nodelet manager) is linked in-process, as roscpp links it.
//   - Every other publisher is reported once (ROS_WARN naming it) and listed (foreignPublishers()).
//   - Each message's bytes are checked (message_bounds.h) against the type's layout and the limits
//     before it is deserialised; one that fails is dropped and counted, with a throttled warning
//     naming the publisher, the field and what is wrong.
//   - With every publisher accepted (`sources` empty), a connection whose last
//     `drop_after_rejections` messages were all rejected (by the checks, or by the callback
//     returning false) is dropped and reported, and is not connected again while that publisher
//     stays registered. An accepted source is never dropped.
// The messages go through roscpp's own subscription queue (queue_size, the callback queue given):
// the callbacks run as they would for a ros::Subscriber, on the connection's thread with an inline
// queue (walker_ros_utils/callback_queues.h).
#pragma once

#include <ros/ros.h>
#include <ros/subscription_callback_helper.h>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "walker_ros_utils/message_bounds.h"
#include "walker_ros_utils/param_checks.h"

namespace ros {
class Subscription;
class Publication;
}  // namespace ros

namespace walker_ros_utils {

struct GuardedSubscriptionOptions {
  std::string topic;                 // resolved in the node handle given to the subscriber
  std::vector<std::string> sources;  // accepted publishers' node names (resolved); empty: every one
  MessageLimits limits;
  ros::CallbackQueueInterface* queue = nullptr;  // null: the node handle's queue
  std::uint32_t queue_size = 100;
  ros::TransportHints transport_hints = ros::TransportHints().tcpNoDelay();
  double poll_period_s = 0.2;                // how often the master is asked who publishes, until a
                                             // publisher is connected and while they change
  double settled_poll_period_s = 1.0;        // how often once settled
  std::uint32_t drop_after_rejections = 50;  // every publisher accepted: rejected in a row
};

struct GuardedSubscriptionCounters {
  std::uint64_t delivered = 0;                // messages handed to the callback
  std::uint64_t rejected_too_large = 0;       // over limits.max_message_bytes
  std::uint64_t rejected_malformed = 0;       // counts or lengths beyond the bytes or the limits
  std::uint64_t rejected_by_callback = 0;     // the callback returned false
  std::uint64_t dropped_connections = 0;      // dropped for rejections in a row (sources empty)
  std::uint64_t foreign_publishers_seen = 0;  // publishers not accepted, ever reported
  std::string last_rejection;                 // "from /node: why", or empty
};

// The part of a guarded subscription that does not depend on the message type.
class GuardedSubscription {
 public:
  // schema: the layout the bytes are checked against; none for "*" subscriptions, whose layout
  // comes from each connection's header (message_definition).
  GuardedSubscription(const ros::NodeHandle& nh, const GuardedSubscriptionOptions& options,
                      const std::string& md5sum, const std::string& datatype,
                      std::shared_ptr<const MessageSchema> schema);
  ~GuardedSubscription();
  GuardedSubscription(const GuardedSubscription&) = delete;
  GuardedSubscription& operator=(const GuardedSubscription&) = delete;

  void start(const ros::SubscriptionCallbackHelperPtr& helper);
  void shutdown();

  // Called by the type's helper, on the thread that delivers the message.
  // "" when the message may be deserialised; else why not (and it is counted).
  std::string checkBytes(const std::uint8_t* data, std::uint32_t size,
                         const ros::M_string& connection_header);
  void delivered(const std::string& publisher, bool accepted);

  const std::string& topic() const { return topic_; }
  const std::vector<std::string>& sources() const { return options_.sources; }
  std::string sourcesText() const;
  // Connected publishers (accepted, remote and in-process).
  std::uint32_t numPublishers() const;
  // Publishers of the topic that are not connected: not accepted, or dropped.
  std::vector<std::string> foreignPublishers() const;
  GuardedSubscriptionCounters counters() const;

 private:
  void pollLoop();
  bool pollOnce();  // true when the topic's publishers changed
  void wake();
  void wakeTheOthers();
  bool linkInProcess();
  void registerWithMaster();
  void unregisterWithMaster();
  void rejected(const std::string& publisher, const std::string& why, bool too_large);
  bool isDropped(const std::string& publisher) const;
  std::shared_ptr<const MessageSchema> schemaFor(const ros::M_string& connection_header);
  class RemoteConnection;
  friend class RemoteConnection;
  void updateConnections(const std::map<std::string, std::string>& wanted);

  ros::NodeHandle nh_;
  GuardedSubscriptionOptions options_;
  std::string topic_;
  std::string md5sum_;
  std::string datatype_;
  std::string me_;
  std::string master_uri_;
  std::string my_uri_;  // this process's XML-RPC URI, as registered
  std::shared_ptr<const MessageSchema> schema_;
  boost::shared_ptr<ros::Subscription> subscription_;

  mutable std::mutex mutex_;  // everything below
  GuardedSubscriptionCounters counters_;
  std::map<std::string, std::uint32_t> rejections_in_a_row_;  // by publisher (sources empty)
  std::set<std::string> dropped_;   // publishers disconnected for rejections
  std::set<std::string> foreign_;   // current publishers not connected
  std::set<std::string> reported_;  // foreign publishers already reported (while present)
  std::map<std::string, std::shared_ptr<const MessageSchema>> header_schemas_;  // by md5sum
  bool registered_ = false;
  boost::weak_ptr<ros::Publication> in_process_publication_;  // poller thread only
  // The remote publishers read, by node name (poller thread; each runs a thread of its own).
  std::map<std::string, std::shared_ptr<RemoteConnection>> connections_;
  std::map<std::string, std::string> uris_;   // publishers' XML-RPC URIs by name (poller)
  std::vector<std::string> last_publishers_;  // the topic's publishers at the last poll
  std::atomic<std::uint32_t> streaming_{0};   // remote connections past their handshake
  bool stop_ = false;
  bool poll_now_ = false;
  bool accepts_this_process_ = false;
  std::condition_variable wake_;
  std::thread poller_;
};

// The typed subscriber. The callback gets roscpp's MessageEvent (the message, the publisher's
// name, the connection header) and returns whether it took the message (false: rejected, which
// counts towards dropping a misbehaving connection when every publisher is accepted).
template <class M>
class GuardedSubscriber {
 public:
  using Event = ros::MessageEvent<M const>;
  using Callback = std::function<bool(const Event&)>;

  GuardedSubscriber() = default;
  GuardedSubscriber(const ros::NodeHandle& nh, const GuardedSubscriptionOptions& options,
                    Callback callback) {
    static const std::shared_ptr<const MessageSchema> schema = compiledSchema();
    core_ = std::make_shared<GuardedSubscription>(nh, options, ros::message_traits::md5sum<M>(),
                                                  ros::message_traits::datatype<M>(), schema);
    core_->start(boost::make_shared<Helper>(core_.get(), std::move(callback)));
  }

  void shutdown() {
    if (core_) core_->shutdown();
  }
  explicit operator bool() const { return static_cast<bool>(core_); }
  std::string getTopic() const { return core_ ? core_->topic() : std::string(); }
  std::uint32_t getNumPublishers() const { return core_ ? core_->numPublishers() : 0; }
  std::vector<std::string> foreignPublishers() const {
    return core_ ? core_->foreignPublishers() : std::vector<std::string>();
  }
  GuardedSubscriptionCounters counters() const {
    return core_ ? core_->counters() : GuardedSubscriptionCounters();
  }
  std::string sourcesText() const { return core_ ? core_->sourcesText() : std::string(); }

 private:
  class Helper : public ros::SubscriptionCallbackHelper {
   public:
    Helper(GuardedSubscription* core, Callback callback)
        : core_(core), callback_(std::move(callback)) {}

    ros::VoidConstPtr deserialize(
        const ros::SubscriptionCallbackHelperDeserializeParams& params) override {
      static const ros::M_string kNoHeader;
      const ros::M_string& header =
          params.connection_header ? *params.connection_header : kNoHeader;
      if (!core_->checkBytes(params.buffer, params.length, header).empty())
        return ros::VoidConstPtr();
      auto msg = boost::make_shared<M>();
      ros::serialization::PreDeserializeParams<M> pre;
      pre.message = msg;
      pre.connection_header = params.connection_header;
      ros::serialization::PreDeserialize<M>::notify(pre);
      ros::serialization::IStream stream(params.buffer, params.length);
      ros::serialization::deserialize(stream, *msg);
      return ros::VoidConstPtr(msg);
    }

    void call(ros::SubscriptionCallbackHelperCallParams& params) override {
      const Event event(boost::static_pointer_cast<M const>(params.event.getConstMessage()),
                        params.event.getConnectionHeaderPtr(), params.event.getReceiptTime());
      const bool accepted = callback_(event);
      core_->delivered(event.getPublisherName(), accepted);
    }
    const std::type_info& getTypeInfo() override { return typeid(M); }
    bool isConst() override { return true; }
    bool hasHeader() override { return ros::message_traits::hasHeader<M>(); }

   private:
    GuardedSubscription* core_;
    Callback callback_;
  };

  // The layout compiled into M; none for a "*" type (topic_tools::ShapeShifter, whose
  // definition is an instance's), which takes each connection's declared layout.
  template <class T, class = void>
  struct HasStaticDefinition : std::false_type {};
  template <class T>
  struct HasStaticDefinition<T, std::void_t<decltype(ros::message_traits::Definition<T>::value())>>
      : std::true_type {};
  static std::shared_ptr<const MessageSchema> compiledSchema() {
    if constexpr (HasStaticDefinition<M>::value)
      return std::make_shared<const MessageSchema>(MessageSchema::parse(
          ros::message_traits::datatype<M>(), ros::message_traits::definition<M>()));
    else
      return nullptr;
  }

  std::shared_ptr<GuardedSubscription> core_;
};

// Node names in text (space- or comma-separated; "" is none), each resolved in `nh`'s namespace
// as caller ids are full names. Throws ros::InvalidNameException for a name that cannot be one.
std::vector<std::string> resolveNodeNames(const ros::NodeHandle& nh, const std::string& text);

// A node's list of source nodes (~state_source, ~command_source, ...: resolveNodeNames of `text`)
// for its guarded subscriptions, read as its parameter checks read: a name that is no node name
// fails `param` in `p`. Given the nodelet's name (its getName()), a nodelet in a manager also
// accepts the manager's name, which a publisher of its own process carries.
std::vector<std::string> readSourceNodes(ParamChecker& p, const ros::NodeHandle& nh,
                                         const std::string& param, const std::string& text,
                                         const std::string& nodelet_name = std::string());

}  // namespace walker_ros_utils
