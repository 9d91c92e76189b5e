#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <ros/callback_queue.h>
#include <ros/header.h>
#include <ros/master.h>
#include <ros/names.h>
#include <ros/network.h>
#include <ros/poll_manager.h>
#include <ros/poll_set.h>
#include <ros/publisher_link.h>
#include <ros/subscription.h>
#include <ros/topic_manager.h>
#include <ros/xmlrpc_manager.h>
#include <sys/socket.h>
#include <unistd.h>
#include <xmlrpcpp/XmlRpcClient.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <sstream>

#include "walker_ros_utils/guarded_subscriber.h"

namespace walker_ros_utils {
namespace {

bool master(const std::string& method, const XmlRpc::XmlRpcValue& args,
            XmlRpc::XmlRpcValue* payload) {
  XmlRpc::XmlRpcValue result;
  return ros::master::execute(method, args, result, *payload, false);
}

// The master's getSystemState, parsed: each topic's publishers and subscribers by node name.
struct SystemState {
  std::map<std::string, std::vector<std::string>> publishers, subscribers;
};

// One getSystemState for every guarded subscription of the process that asks within
// `max_age`: a controller's two subscriptions, or a nodelet manager's, share it.
std::shared_ptr<const SystemState> systemState(const std::string& me,
                                               std::chrono::steady_clock::duration max_age) {
  static std::mutex mutex;
  static std::shared_ptr<const SystemState> cached;
  static std::chrono::steady_clock::time_point fetched;
  std::lock_guard<std::mutex> lock(mutex);
  const auto now = std::chrono::steady_clock::now();
  if (cached && now - fetched < max_age) return cached;
  XmlRpc::XmlRpcValue args, state;
  args[0] = me;
  if (!master("getSystemState", args, &state) ||
      state.getType() != XmlRpc::XmlRpcValue::TypeArray || state.size() < 2)
    return nullptr;
  auto parsed = std::make_shared<SystemState>();
  for (int kind = 0; kind < 2; ++kind) {
    XmlRpc::XmlRpcValue& entries = state[kind];
    if (entries.getType() != XmlRpc::XmlRpcValue::TypeArray) return nullptr;
    auto& into = kind == 0 ? parsed->publishers : parsed->subscribers;
    for (int i = 0; i < entries.size(); ++i) {
      XmlRpc::XmlRpcValue& entry = entries[i];
      if (entry.getType() != XmlRpc::XmlRpcValue::TypeArray || entry.size() < 2 ||
          entry[0].getType() != XmlRpc::XmlRpcValue::TypeString ||
          entry[1].getType() != XmlRpc::XmlRpcValue::TypeArray)
        continue;
      std::vector<std::string>& names = into[static_cast<std::string>(entry[0])];
      for (int n = 0; n < entry[1].size(); ++n)
        if (entry[1][n].getType() == XmlRpc::XmlRpcValue::TypeString)
          names.push_back(static_cast<std::string>(entry[1][n]));
    }
  }
  cached = parsed;
  fetched = now;
  return cached;
}

bool lookUpNode(const std::string& me, const std::string& name, std::string* uri) {
  XmlRpc::XmlRpcValue args, payload;
  args[0] = me;
  args[1] = name;
  if (!master("lookupNode", args, &payload) || payload.getType() != XmlRpc::XmlRpcValue::TypeString)
    return false;
  *uri = static_cast<std::string>(payload);
  return !uri->empty();
}

std::string headerValue(const ros::M_string& header, const std::string& key) {
  const auto it = header.find(key);
  return it == header.end() ? std::string() : it->second;
}

}  // namespace

std::vector<std::string> resolveNodeNames(const ros::NodeHandle& nh, const std::string& text) {
  std::vector<std::string> names;
  std::string word;
  std::istringstream in(text);
  while (in >> word) {
    std::string::size_type start = 0;
    while (start <= word.size()) {
      const auto comma = word.find(',', start);
      const std::string name =
          word.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      if (!name.empty()) names.push_back(nh.resolveName(name));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  return names;
}

std::vector<std::string> readSourceNodes(ParamChecker& p, const ros::NodeHandle& nh,
                                         const std::string& param, const std::string& text,
                                         const std::string& nodelet_name) {
  std::vector<std::string> names;
  try {
    names = resolveNodeNames(nh, text);
  } catch (const ros::InvalidNameException& e) {
    p.fail(param, "'" + text + "' names something that is not a node name: " + e.what());
  }
  if (!names.empty() && !nodelet_name.empty() && ros::this_node::getName() != nodelet_name)
    names.push_back(ros::this_node::getName());
  return names;
}

namespace {

constexpr std::uint32_t kMaxHeaderBytes = 64 * 1024;  // a connection header is a few hundred
constexpr double kNegotiationTimeoutS = 3.0;          // requestTopic and the TCP handshake

// roscpp's PublisherLink, standing for one of our connections inside the ros::Subscription (which
// counts the messages and names the publisher from it); the reading is ours.
class LinkRecord : public ros::PublisherLink {
 public:
  LinkRecord(const ros::SubscriptionPtr& parent, const std::string& uri,
             const ros::TransportHints& hints, std::string info)
      : ros::PublisherLink(parent, uri, hints), info_(std::move(info)) {}
  void handleMessage(const ros::SerializedMessage&, bool, bool) override {}
  std::string getTransportType() override { return "TCPROS"; }
  std::string getTransportInfo() override { return info_; }
  void drop() override {}
  void received(std::uint32_t bytes) {
    stats_.bytes_received_ += bytes;
    ++stats_.messages_received_;
  }

 private:
  std::string info_;
};

void appendField(std::vector<std::uint8_t>* out, const std::string& key, const std::string& value) {
  const std::string field = key + "=" + value;
  const std::uint32_t n = static_cast<std::uint32_t>(field.size());
  const std::uint8_t* p = reinterpret_cast<const std::uint8_t*>(&n);
  out->insert(out->end(), p, p + 4);
  out->insert(out->end(), field.begin(), field.end());
}

// The process's guarded subscriptions: a poll that finds the publishers changed wakes the others
// (they use the same getSystemState), so that the subscriptions of one node connect to a new
// publisher in the same round (a controller's joint_states and walker/state), not a period apart.
std::mutex g_registry_mutex;
std::set<GuardedSubscription*>& registry() {
  static std::set<GuardedSubscription*> subscriptions;
  return subscriptions;
}
}  // namespace

// One accepted remote publisher: requestTopic, the TCPROS header exchange (on a thread of its
// own, with deadlines), then its length-prefixed messages read on roscpp's poll thread, as roscpp
// reads its own connections, but without blocking and with a budget per wake-up: a message's
// length is checked before a byte of its body is stored (a longer one is read through a small
// buffer and discarded), and at most kMessagesPerWake messages or kBytesPerWake bytes are taken
// from the socket before the poll thread serves its other sockets. Callbacks on an inline queue
// run there, and what they publish leaves from the poll thread itself (a publish from another
// thread wakes the poll thread through its signal pipe: two more context switches a message).
// Ends (finished()) on an error, the publisher's close, a drop, or stop(); the poller starts
// another while the publisher stays accepted.
class GuardedSubscription::RemoteConnection
    : public std::enable_shared_from_this<RemoteConnection> {
 public:
  RemoteConnection(GuardedSubscription* owner, std::string publisher, std::string uri)
      : owner_(owner), publisher_(std::move(publisher)), uri_(std::move(uri)) {}
  ~RemoteConnection() { stop(); }

  void start() {
    std::weak_ptr<RemoteConnection> self = shared_from_this();
    thread_ = std::thread([self] {
      if (auto c = self.lock()) c->negotiate();
    });
  }
  // Returns when no callback of this connection runs any more (the owner may go after it).
  void stop() {
    stop_ = true;
    {
      std::lock_guard<std::mutex> lock(fd_mutex_);
      if (fd_ >= 0 && !streaming_) ::shutdown(fd_, SHUT_RDWR);  // wakes the negotiation
    }
    if (thread_.joinable()) {
      if (thread_.get_id() == std::this_thread::get_id())
        thread_.detach();  // the last owner let go on the negotiation thread itself
      else
        thread_.join();
    }
    std::lock_guard<std::recursive_mutex> calling(callback_mutex_);  // waits for onReadable
    close("");
  }
  bool finished() const { return finished_.load(); }
  const std::string& uri() const { return uri_; }

 private:
  static constexpr int kMessagesPerWake = 16;
  static constexpr std::size_t kBytesPerWake = 256 * 1024;

  void negotiate() {
    std::string why;
    if (connect(&why) && handshake(&why) && !stop_) {
      std::lock_guard<std::mutex> lock(fd_mutex_);
      if (!stop_) {
        const int flags = fcntl(fd_, F_GETFL, 0);
        fcntl(fd_, F_SETFL, flags | O_NONBLOCK);
        limit_ = static_cast<std::uint32_t>(
            std::min<std::size_t>(owner_->options_.limits.max_message_bytes, 0x7FFFFFFF));
        streaming_ = true;
        ++owner_->streaming_;
        std::weak_ptr<RemoteConnection> self = shared_from_this();
        ros::PollSet& poll_set = ros::PollManager::instance()->getPollSet();
        poll_set.addSocket(fd_, [self](int) {
          if (auto c = self.lock()) c->onReadable();
        });
        poll_set.addEvents(fd_, POLLIN);
        return;
      }
    }
    close(why);
  }

  // On roscpp's poll thread (level-triggered: what is left comes in its next round).
  void onReadable() {
    std::lock_guard<std::recursive_mutex> calling(callback_mutex_);
    if (stop_) return;
    std::unique_lock<std::mutex> lock(fd_mutex_);
    if (fd_ < 0 || !streaming_) return;
    std::size_t bytes = 0;
    for (int messages = 0; messages < kMessagesPerWake && bytes < kBytesPerWake;) {
      std::string why;
      const Progress p = step(&bytes, &why);
      if (p == Progress::kWait) return;
      if (p == Progress::kEnded) {
        lock.unlock();
        close(why);
        return;
      }
      if (p == Progress::kMessage) {
        ++messages;
        boost::shared_array<std::uint8_t> body;
        body.swap(body_);
        const std::uint32_t size = size_;
        lock.unlock();  // the callback may publish, or stop this connection
        link_->received(size);
        owner_->subscription_->handleMessage(ros::SerializedMessage(body, size), true, false,
                                             header_values_, link_);
        if (owner_->isDropped(publisher_)) {
          close("dropped for rejected messages");
          return;
        }
        lock.lock();
        if (fd_ < 0 || !streaming_) return;
      }
    }
  }

  enum class Progress { kWait, kMore, kMessage, kEnded };

  // One non-blocking read toward the next message. Call with fd_mutex_ held.
  Progress step(std::size_t* bytes, std::string* why) {
    if (have_ < 4) {  // the length prefix
      const ssize_t n =
          ::recv(fd_, reinterpret_cast<std::uint8_t*>(&size_) + have_, 4 - have_, MSG_DONTWAIT);
      if (n <= 0) return ended(n, why);
      have_ += static_cast<std::uint32_t>(n);
      if (have_ < 4) return Progress::kWait;
      filled_ = 0;
      if (size_ > limit_) {
        std::ostringstream s;
        s << size_ << " bytes: more than the " << limit_ << " bytes allowed on " << owner_->topic_;
        owner_->rejected(publisher_, s.str(), true);
        discard_ = size_;
        if (owner_->isDropped(publisher_)) {
          *why = "dropped for rejected messages";
          return Progress::kEnded;
        }
        return Progress::kMore;
      }
      body_.reset(new std::uint8_t[size_ > 0 ? size_ : 1]);
    }
    if (discard_ > 0) {  // refused from its length alone: read through a small buffer
      std::uint8_t sink[4096];
      const ssize_t n =
          ::recv(fd_, sink, std::min<std::uint64_t>(discard_, sizeof sink), MSG_DONTWAIT);
      if (n <= 0) return ended(n, why);
      discard_ -= static_cast<std::uint64_t>(n);
      *bytes += static_cast<std::size_t>(n);
      if (discard_ == 0) have_ = 0;
      return Progress::kMore;
    }
    if (filled_ < size_) {
      const ssize_t n = ::recv(fd_, body_.get() + filled_, size_ - filled_, MSG_DONTWAIT);
      if (n <= 0) return ended(n, why);
      filled_ += static_cast<std::uint32_t>(n);
      *bytes += static_cast<std::size_t>(n);
      if (filled_ < size_) return Progress::kMore;
    }
    have_ = 0;
    return Progress::kMessage;
  }

  Progress ended(ssize_t n, std::string* why) {
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR))
      return Progress::kWait;
    *why = n == 0 ? "closed by the publisher" : std::string("read failed: ") + std::strerror(errno);
    return Progress::kEnded;
  }

  // Takes the socket out of the poll set and closes it (once); `why` is logged unless stopped.
  void close(const std::string& why) {
    {
      std::lock_guard<std::mutex> lock(fd_mutex_);
      if (fd_ >= 0) {
        if (streaming_) {
          ros::PollManager::instance()->getPollSet().delSocket(fd_);
          --owner_->streaming_;
          streaming_ = false;
        }
        ::close(fd_);
        fd_ = -1;
      }
      if (finished_) return;
      finished_ = true;
    }
    if (!stop_ && !why.empty())
      ROS_WARN_THROTTLE(5.0, "%s: the connection to %s (%s) for %s ended: %s", owner_->me_.c_str(),
                        publisher_.c_str(), uri_.c_str(), owner_->topic_.c_str(), why.c_str());
  }

  // requestTopic over XML-RPC, then a TCP connection to the host and port it names.
  bool connect(std::string* why) {
    std::string host;
    std::uint32_t port = 0;
    if (!ros::network::splitURI(uri_, host, port)) {
      *why = "the publisher's URI cannot be read";
      return false;
    }
    XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
    XmlRpc::XmlRpcValue params, protocols, tcpros, result;
    tcpros[0] = std::string("TCPROS");
    protocols[0] = tcpros;
    params[0] = owner_->me_;
    params[1] = owner_->topic_;
    params[2] = protocols;
    if (!client.executeNonBlock("requestTopic", params)) {
      *why = "requestTopic could not be sent";
      return false;
    }
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(kNegotiationTimeoutS);
    // The client's own dispatcher, driven here in slices: a deadline and stop() end the wait.
    while (!client.executeCheckDone(result)) {
      if (stop_ || std::chrono::steady_clock::now() > deadline) {
        *why = "requestTopic was not answered";
        return false;
      }
      client._disp.work(0.01);
    }
    if (client.isFault() || result.getType() != XmlRpc::XmlRpcValue::TypeArray ||
        result.size() < 3 || result[0].getType() != XmlRpc::XmlRpcValue::TypeInt ||
        static_cast<int>(result[0]) != 1 || result[2].getType() != XmlRpc::XmlRpcValue::TypeArray ||
        result[2].size() < 3 || result[2][1].getType() != XmlRpc::XmlRpcValue::TypeString ||
        result[2][2].getType() != XmlRpc::XmlRpcValue::TypeInt) {
      *why = "requestTopic was refused or answered in no form of TCPROS";
      return false;
    }
    const std::string tcp_host = result[2][1];
    const int tcp_port = result[2][2];
    addrinfo hints{}, *found = nullptr;
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    if (getaddrinfo(tcp_host.c_str(), std::to_string(tcp_port).c_str(), &hints, &found) != 0 ||
        !found) {
      *why = "the publisher's host " + tcp_host + " cannot be resolved";
      return false;
    }
    int fd = ::socket(found->ai_family, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd >= 0 && ::connect(fd, found->ai_addr, found->ai_addrlen) != 0) {
      ::close(fd);
      fd = -1;
    }
    freeaddrinfo(found);
    if (fd < 0) {
      *why = "cannot connect to " + tcp_host + ":" + std::to_string(tcp_port) + ": " +
             std::strerror(errno);
      return false;
    }
    const int one = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    std::lock_guard<std::mutex> lock(fd_mutex_);
    fd_ = fd;
    if (stop_) ::shutdown(fd_, SHUT_RDWR);
    info_ =
        "TCPROS connection to " + tcp_host + ":" + std::to_string(tcp_port) + " (walker guarded)";
    return true;
  }

  bool handshake(std::string* why) {
    std::vector<std::uint8_t> header(4);
    appendField(&header, "callerid", owner_->me_);
    appendField(&header, "topic", owner_->topic_);
    appendField(&header, "md5sum", owner_->md5sum_);
    appendField(&header, "type", owner_->datatype_);
    appendField(&header, "tcp_nodelay",
                owner_->options_.transport_hints.getTCPNoDelay() ? "1" : "0");
    const std::uint32_t length = static_cast<std::uint32_t>(header.size() - 4);
    std::memcpy(header.data(), &length, 4);
    if (!writeFully(header.data(), header.size())) {
      *why = "the connection header could not be sent";
      return false;
    }
    // The publisher's header, with a deadline (a peer that never answers is not waited for).
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(kNegotiationTimeoutS * 1000)) <= 0) {
      *why = "no connection header came back";
      return false;
    }
    std::uint32_t size = 0;
    if (!readFully(reinterpret_cast<std::uint8_t*>(&size), 4) || size > kMaxHeaderBytes) {
      *why = "no usable connection header came back";
      return false;
    }
    boost::shared_array<std::uint8_t> bytes(new std::uint8_t[size]);
    if (!readFully(bytes.get(), size)) {
      *why = "the connection header was cut short";
      return false;
    }
    ros::Header parsed;
    std::string error;
    if (!parsed.parse(bytes, size, error)) {
      *why = "the connection header is not one: " + error;
      return false;
    }
    std::string value;
    if (parsed.getValue("error", value)) {
      *why = "the publisher refused: " + value;
      return false;
    }
    std::string callerid;
    parsed.getValue("callerid", callerid);
    if (!owner_->options_.sources.empty() && callerid != publisher_) {
      *why = "the publisher at that URI calls itself '" + callerid + "', not " + publisher_;
      return false;
    }
    std::string md5;
    parsed.getValue("md5sum", md5);
    if (owner_->md5sum_ != "*" && md5 != owner_->md5sum_ && md5 != "*") {
      *why = "it publishes another type (md5sum " + md5 + ")";
      return false;
    }
    header_values_ = parsed.getValues();
    link_ = boost::make_shared<LinkRecord>(owner_->subscription_, uri_,
                                           owner_->options_.transport_hints, info_);
    if (!link_->setHeader(parsed)) {
      *why = "the connection header lacks md5sum or type";
      return false;
    }
    return true;
  }

  bool readFully(std::uint8_t* data, std::size_t size) {
    while (size > 0) {
      const ssize_t n = ::recv(fd_, data, size, MSG_WAITALL);
      if (n > 0) {
        data += n;
        size -= static_cast<std::size_t>(n);
      } else if (n < 0 && errno == EINTR) {
        continue;
      } else {
        return false;
      }
    }
    return true;
  }

  bool writeFully(const std::uint8_t* data, std::size_t size) {
    while (size > 0) {
      const ssize_t n = ::send(fd_, data, size, MSG_NOSIGNAL);
      if (n > 0) {
        data += n;
        size -= static_cast<std::size_t>(n);
      } else if (n < 0 && errno == EINTR) {
        continue;
      } else {
        return false;
      }
    }
    return true;
  }

  GuardedSubscription* owner_;
  const std::string publisher_;
  const std::string uri_;
  std::string info_;
  boost::shared_ptr<ros::M_string> header_values_;
  boost::shared_ptr<LinkRecord> link_;
  std::recursive_mutex callback_mutex_;  // held while onReadable runs (stop() waits on it)
  std::mutex fd_mutex_;                  // the socket and the read state below
  int fd_ = -1;
  bool streaming_ = false;  // in roscpp's poll set
  std::uint32_t limit_ = 0;
  std::uint32_t size_ = 0, have_ = 0, filled_ = 0;  // the message being read
  std::uint64_t discard_ = 0;                       // bytes of a refused message still to skip
  boost::shared_array<std::uint8_t> body_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> finished_{false};
  std::thread thread_;
};

GuardedSubscription::GuardedSubscription(const ros::NodeHandle& nh,
                                         const GuardedSubscriptionOptions& options,
                                         const std::string& md5sum, const std::string& datatype,
                                         std::shared_ptr<const MessageSchema> schema)
    : nh_(nh),
      options_(options),
      topic_(nh.resolveName(options.topic)),
      md5sum_(md5sum),
      datatype_(datatype),
      me_(ros::this_node::getName()),
      master_uri_(ros::master::getURI()),
      schema_(std::move(schema)) {}

GuardedSubscription::~GuardedSubscription() { shutdown(); }

void GuardedSubscription::start(const ros::SubscriptionCallbackHelperPtr& helper) {
  my_uri_ = ros::XMLRPCManager::instance()->getServerURI();
  subscription_ =
      boost::make_shared<ros::Subscription>(topic_, md5sum_, datatype_, options_.transport_hints);
  ros::CallbackQueueInterface* queue = options_.queue ? options_.queue : nh_.getCallbackQueue();
  if (!queue) queue = ros::getGlobalCallbackQueue();
  subscription_->addCallback(helper, md5sum_, queue, options_.queue_size, ros::VoidConstPtr(),
                             false);
  if (options_.sources.empty())
    ROS_DEBUG("%s: %s from every publisher (messages checked: at most %zu bytes)", me_.c_str(),
              topic_.c_str(), options_.limits.max_message_bytes);
  else
    ROS_INFO("%s: %s from %s only (no other publisher is connected; at most %zu bytes a message)",
             me_.c_str(), topic_.c_str(), sourcesText().c_str(), options_.limits.max_message_bytes);
  // Named as a source (a nodelet manager's own name): its publications are looked for locally.
  accepts_this_process_ =
      std::find(options_.sources.begin(), options_.sources.end(), me_) != options_.sources.end();
  pollOnce();  // connects to publishers already there before start() returns
  {
    std::lock_guard<std::mutex> lock(g_registry_mutex);
    registry().insert(this);
  }
  poller_ = std::thread([this] { pollLoop(); });
}

void GuardedSubscription::shutdown() {
  {
    std::lock_guard<std::mutex> lock(g_registry_mutex);
    registry().erase(this);
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stop_) return;
    stop_ = true;
  }
  wake_.notify_all();
  if (poller_.joinable()) poller_.join();
  for (auto& c : connections_) c.second->stop();
  connections_.clear();
  if (subscription_) subscription_->shutdown();
  bool registered;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    registered = registered_;
  }
  if (registered) unregisterWithMaster();
}

// With a client of its own, not roscpp's: this runs after roscpp has shut down too (a node ended
// by the master's or rosnode's shutdown destroys its subscriptions after ros::shutdown()), and a
// registration left behind would list a dead node as the topic's subscriber.
void GuardedSubscription::unregisterWithMaster() {
  std::string host;
  std::uint32_t port = 0;
  if (!ros::network::splitURI(master_uri_, host, port)) return;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue args, result;
  args[0] = me_;
  args[1] = topic_;
  args[2] = my_uri_;
  if (!client.executeNonBlock("unregisterSubscriber", args)) return;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (!client.executeCheckDone(result) && std::chrono::steady_clock::now() < deadline)
    client._disp.work(0.01);
}

std::string GuardedSubscription::sourcesText() const {
  if (options_.sources.empty()) return "every publisher";
  std::string s;
  for (const auto& n : options_.sources) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::uint32_t GuardedSubscription::numPublishers() const {
  // roscpp's subscription holds the in-process links; the remote ones are ours.
  return (subscription_ ? subscription_->getNumPublishers() : 0) + streaming_.load();
}

bool GuardedSubscription::isDropped(const std::string& publisher) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dropped_.count(publisher) > 0;
}

void GuardedSubscription::updateConnections(const std::map<std::string, std::string>& wanted) {
  for (auto it = connections_.begin(); it != connections_.end();) {
    const auto w = wanted.find(it->first);
    if (w == wanted.end() || w->second != it->second->uri() || it->second->finished()) {
      if (it->second->finished()) uris_.erase(it->first);  // asked for again next time
      it->second->stop();
      it = connections_.erase(it);
    } else {
      ++it;
    }
  }
  for (const auto& w : wanted) {
    if (connections_.count(w.first)) continue;
    auto c = std::make_shared<RemoteConnection>(this, w.first, w.second);
    c->start();
    connections_[w.first] = c;
  }
}

std::vector<std::string> GuardedSubscription::foreignPublishers() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> names(foreign_.begin(), foreign_.end());
  for (const auto& d : dropped_)
    if (!foreign_.count(d)) names.push_back(d);
  return names;
}

GuardedSubscriptionCounters GuardedSubscription::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

std::shared_ptr<const MessageSchema> GuardedSubscription::schemaFor(const ros::M_string& header) {
  if (schema_) return schema_;
  // A "*" subscription: the layout the publisher declares, parsed once per type.
  const std::string md5 = headerValue(header, "md5sum");
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = header_schemas_.find(md5);
    if (it != header_schemas_.end()) return it->second;
  }
  std::shared_ptr<const MessageSchema> schema;
  try {
    schema = std::make_shared<const MessageSchema>(MessageSchema::parse(
        headerValue(header, "type"), headerValue(header, "message_definition")));
  } catch (const std::invalid_argument&) {
    schema.reset();  // cached as unusable: every message of that connection is refused
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (header_schemas_.size() < 64) header_schemas_[md5] = schema;
  return schema;
}

std::string GuardedSubscription::checkBytes(const std::uint8_t* data, std::uint32_t size,
                                            const ros::M_string& header) {
  const std::string publisher = headerValue(header, "callerid");
  if (size > options_.limits.max_message_bytes) {
    std::ostringstream s;
    s << size << " bytes: more than the " << options_.limits.max_message_bytes
      << " bytes allowed on " << topic_;
    rejected(publisher, s.str(), true);
    return s.str();
  }
  const std::shared_ptr<const MessageSchema> schema = schemaFor(header);
  std::string why = schema ? schema->check(data, size, options_.limits)
                           : "its connection's message_definition is not a message definition";
  if (!why.empty()) rejected(publisher, why, false);
  return why;
}

void GuardedSubscription::rejected(const std::string& publisher, const std::string& why,
                                   bool too_large) {
  std::uint64_t total;
  bool drop = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++(too_large ? counters_.rejected_too_large : counters_.rejected_malformed);
    counters_.last_rejection = "from " + publisher + ": " + why;
    total = counters_.rejected_too_large + counters_.rejected_malformed;
    if (options_.sources.empty() &&
        ++rejections_in_a_row_[publisher] >= options_.drop_after_rejections &&
        !dropped_.count(publisher)) {
      dropped_.insert(publisher);
      ++counters_.dropped_connections;
      drop = true;
    }
  }
  ROS_WARN_THROTTLE(1.0, "%s: rejected a message on %s from %s: %s (%llu rejected so far)",
                    me_.c_str(), topic_.c_str(), publisher.c_str(), why.c_str(),
                    static_cast<unsigned long long>(total));
  if (drop) {
    ROS_ERROR(
        "%s: dropped the connection from %s on %s: its last %u messages were all rejected "
        "(last: %s); it is not connected again while it stays registered",
        me_.c_str(), publisher.c_str(), topic_.c_str(), options_.drop_after_rejections,
        why.c_str());
    wake_.notify_all();
  }
}

void GuardedSubscription::delivered(const std::string& publisher, bool accepted) {
  bool drop = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.delivered;
    if (accepted) {
      if (options_.sources.empty()) rejections_in_a_row_[publisher] = 0;
      return;
    }
    ++counters_.rejected_by_callback;
    if (options_.sources.empty() &&
        ++rejections_in_a_row_[publisher] >= options_.drop_after_rejections &&
        !dropped_.count(publisher) && publisher != me_) {
      dropped_.insert(publisher);
      ++counters_.dropped_connections;
      drop = true;
    }
  }
  if (drop) {
    ROS_ERROR(
        "%s: dropped the connection from %s on %s: its last %u messages were all rejected; it is "
        "not connected again while it stays registered",
        me_.c_str(), publisher.c_str(), topic_.c_str(), options_.drop_after_rejections);
    wake_.notify_all();
  }
}

void GuardedSubscription::wake() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    poll_now_ = true;
  }
  wake_.notify_all();
}

void GuardedSubscription::wakeTheOthers() {
  std::lock_guard<std::mutex> lock(g_registry_mutex);
  for (GuardedSubscription* other : registry())
    if (other != this) other->wake();
}

bool GuardedSubscription::linkInProcess() {
  const ros::PublicationPtr publication = ros::TopicManager::instance()->lookupPublication(topic_);
  if (!publication) return false;
  // Linked once per publication (a nodelet that advertises again makes a new one).
  if (publication != in_process_publication_.lock()) {
    subscription_->addLocalConnection(publication);
    in_process_publication_ = publication;
  }
  return true;
}

void GuardedSubscription::pollLoop() {
  auto seconds = [](double s) {
    return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(s));
  };
  // Often while no publisher is connected or the topic's publishers change; else seldom, so
  // that a settled run asks the (Python) master little.
  const auto fast = seconds(options_.poll_period_s);
  const auto slow = seconds(options_.settled_poll_period_s);
  // A publisher in this process (a nodelet manager's) needs no master: looked for every 10 ms
  // until it is there, so that nodelets link as soon as one advertises.
  const auto local = std::chrono::milliseconds(10);
  bool changed = true;
  auto next_poll = std::chrono::steady_clock::now() + fast;
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    const bool look_locally = accepts_this_process_ && in_process_publication_.expired();
    const auto until =
        look_locally ? std::min(next_poll, std::chrono::steady_clock::now() + local) : next_poll;
    wake_.wait_until(lock, until, [this] { return stop_ || poll_now_; });
    if (stop_) break;
    const bool now = poll_now_ || std::chrono::steady_clock::now() >= next_poll;
    poll_now_ = false;
    lock.unlock();
    if (look_locally && ros::ok()) linkInProcess();
    if (now) {
      changed = pollOnce();
      next_poll =
          std::chrono::steady_clock::now() + (changed || numPublishers() == 0 ? fast : slow);
    }
    lock.lock();
  }
}

void GuardedSubscription::registerWithMaster() {
  XmlRpc::XmlRpcValue args, payload;
  args[0] = me_;
  args[1] = topic_;
  args[2] = datatype_;
  args[3] = my_uri_;
  if (master("registerSubscriber", args, &payload)) {
    std::lock_guard<std::mutex> lock(mutex_);
    registered_ = true;
  }
}

bool GuardedSubscription::pollOnce() {
  if (!ros::ok()) return false;  // shutting down: nothing is registered or connected again
  const std::shared_ptr<const SystemState> state =
      systemState(me_, std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(0.5 * options_.poll_period_s)));
  if (!state) return false;  // the master is away: the connections made go on
  const auto pubs = state->publishers.find(topic_);
  const std::vector<std::string> publishers =
      pubs == state->publishers.end() ? std::vector<std::string>() : pubs->second;
  const auto subs = state->subscribers.find(topic_);
  const bool subscribed =
      subs != state->subscribers.end() &&
      std::find(subs->second.begin(), subs->second.end(), me_) != subs->second.end();
  if (!subscribed) registerWithMaster();  // at start, and again with a restarted master
  const bool changed = publishers != last_publishers_;
  last_publishers_ = publishers;
  std::map<std::string, std::string> wanted;  // accepted remote publishers: name -> URI
  std::vector<std::string> newly_foreign;
  bool in_process = false;
  std::set<std::string> present(publishers.begin(), publishers.end());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // A dropped publisher that left the topic may come back (a new connection, a new chance).
    for (auto it = dropped_.begin(); it != dropped_.end();)
      it = present.count(*it) ? std::next(it) : dropped_.erase(it);
    foreign_.clear();
    for (auto it = reported_.begin(); it != reported_.end();)
      it = present.count(*it) ? std::next(it) : reported_.erase(it);
  }
  for (const std::string& name : publishers) {
    const bool accepted =
        options_.sources.empty() ||
        std::find(options_.sources.begin(), options_.sources.end(), name) != options_.sources.end();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!accepted || dropped_.count(name)) {
        foreign_.insert(name);
        if (!accepted && reported_.insert(name).second) {
          ++counters_.foreign_publishers_seen;
          newly_foreign.push_back(name);
        }
        continue;
      }
    }
    if (name == me_) {
      in_process = true;
      continue;
    }
    // A publisher's URI is asked for once; again when its connection ended (a restarted node
    // of the same name has another).
    auto known = uris_.find(name);
    if (known == uris_.end()) {
      std::string uri;
      if (lookUpNode(me_, name, &uri)) known = uris_.emplace(name, uri).first;
    }
    if (known != uris_.end()) wanted[name] = known->second;
  }
  for (auto it = uris_.begin(); it != uris_.end();)
    it = std::find(publishers.begin(), publishers.end(), it->first) == publishers.end()
             ? uris_.erase(it)
             : std::next(it);
  for (const std::string& name : newly_foreign)
    ROS_WARN(
        "%s: %s has a publisher that is not an accepted source: %s (accepted: %s); it is not "
        "connected and nothing it sends is read",
        me_.c_str(), topic_.c_str(), name.c_str(), sourcesText().c_str());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stop_) return changed;
  }
  updateConnections(wanted);
  if (in_process) linkInProcess();
  if (changed) wakeTheOthers();
  return changed;
}

}  // namespace walker_ros_utils
