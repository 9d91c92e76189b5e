/* libwalker_bind.so: binds every wildcard listening socket of a process to one address.
 *
 * ROS 1 cannot be told where to listen: roscpp's XML-RPC server (XmlRpcSocket::bind) always
 * binds INADDR_ANY / in6addr_any, and roscpp's TCPROS/UDPROS servers and rospy/rosmaster bind
 * the wildcard address unless ROS_IP/ROS_HOSTNAME is a loopback name. Preloaded
 * (LD_PRELOAD, normally through `rosrun walker_ros_utils walker_bound`), this library rewrites
 * bind() calls on the wildcard address into the configured one:
 *
 *   WALKER_BIND_ADDRESS   the address (IPv4 or IPv6 literal); when unset or empty, ROS_IP
 *
 *   AF_INET  0.0.0.0:P  -> ADDR:P        (an IPv6 ADDR: refused, EADDRNOTAVAIL, unless it is
 *                                         an IPv4-mapped ::ffff:a.b.c.d)
 *   AF_INET6 [::]:P     -> [ADDR]:P      (an IPv4 ADDR: [::ffff:ADDR]:P, i.e. IPv4 only)
 *   listen() on a socket never bound    -> bound to ADDR:0 first (the kernel would pick 0.0.0.0)
 *
 * Binds to a specific address, and sockets of other families (Unix, netlink), are left alone.
 * Fails closed: with no usable address every wildcard bind fails with EADDRNOTAVAIL (one line on
 * stderr says why) instead of listening on every interface.
 *
 * Not covered (see README.md, "Network"): programs that do not call libc's bind() through the
 * dynamic linker (static binaries, raw syscalls), and setuid / file-capability programs, for
 * which the dynamic linker ignores LD_PRELOAD and removes it from the environment of what they
 * start. Client sockets (connect() without bind()) are bound by the kernel to the route's source
 * address; they take traffic only from their peer. */
#define _GNU_SOURCE
#include <arpa/inet.h>
#include <dlfcn.h>
#include <errno.h>
#include <netinet/in.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

typedef int (*bind_function)(int, const struct sockaddr*, socklen_t);
typedef int (*listen_function)(int, int);

static pthread_once_t init_once = PTHREAD_ONCE_INIT;
static bind_function real_bind;
static listen_function real_listen;
static int have_v4; /* the IPv4 address to use for AF_INET binds */
static struct in_addr address_v4;
static int have_v6; /* the IPv6 address (possibly IPv4-mapped) to use for AF_INET6 binds */
static struct in6_addr address_v6;
static char address_text[INET6_ADDRSTRLEN + 1];
static const char* address_source = "WALKER_BIND_ADDRESS";
static int warned;

static void init(void) {
  real_bind = (bind_function)dlsym(RTLD_NEXT, "bind");
  real_listen = (listen_function)dlsym(RTLD_NEXT, "listen");
  const char* text = getenv("WALKER_BIND_ADDRESS");
  if (text == NULL || text[0] == '\0') {
    text = getenv("ROS_IP");
    address_source = "ROS_IP";
  }
  if (text == NULL || text[0] == '\0') {
    address_source = NULL;
    return;
  }
  snprintf(address_text, sizeof address_text, "%s", text);
  if (inet_pton(AF_INET, text, &address_v4) == 1) {
    have_v4 = 1;
    have_v6 = 1; /* ::ffff:a.b.c.d */
    memset(&address_v6, 0, sizeof address_v6);
    address_v6.s6_addr[10] = 0xff;
    address_v6.s6_addr[11] = 0xff;
    memcpy(&address_v6.s6_addr[12], &address_v4, 4);
  } else if (inet_pton(AF_INET6, text, &address_v6) == 1) {
    have_v6 = 1;
    if (IN6_IS_ADDR_V4MAPPED(&address_v6)) {
      have_v4 = 1;
      memcpy(&address_v4, &address_v6.s6_addr[12], 4);
    }
  }
}

static int refuse(int family) {
  if (!__atomic_exchange_n(&warned, 1, __ATOMIC_RELAXED)) {
    char line[256];
    int n;
    if (address_source == NULL) {
      n = snprintf(line, sizeof line,
                   "libwalker_bind: neither WALKER_BIND_ADDRESS nor ROS_IP is set: refusing to "
                   "listen on every interface (pid %d)\n",
                   (int)getpid());
    } else if (!have_v4 && !have_v6) {
      n = snprintf(line, sizeof line,
                   "libwalker_bind: %s=%s is not an IP address: refusing to listen on every "
                   "interface (pid %d)\n",
                   address_source, address_text, (int)getpid());
    } else {
      n = snprintf(line, sizeof line,
                   "libwalker_bind: %s=%s has no %s form: refusing to listen on every %s "
                   "interface (pid %d)\n",
                   address_source, address_text, family == AF_INET ? "IPv4" : "IPv6",
                   family == AF_INET ? "IPv4" : "IPv6", (int)getpid());
    }
    if (n > 0) {
      ssize_t ignored =
          write(STDERR_FILENO, line, (size_t)n < sizeof line ? (size_t)n : sizeof line - 1);
      (void)ignored;
    }
  }
  errno = EADDRNOTAVAIL;
  return -1;
}

int bind(int fd, const struct sockaddr* addr, socklen_t len) {
  pthread_once(&init_once, init);
  if (real_bind == NULL) {
    errno = ENOSYS;
    return -1;
  }
  if (addr != NULL && addr->sa_family == AF_INET && len >= (socklen_t)sizeof(struct sockaddr_in)) {
    const struct sockaddr_in* in = (const struct sockaddr_in*)addr;
    if (in->sin_addr.s_addr == htonl(INADDR_ANY)) {
      if (!have_v4) return refuse(AF_INET);
      struct sockaddr_in bound = *in;
      bound.sin_addr = address_v4;
      return real_bind(fd, (const struct sockaddr*)&bound, sizeof bound);
    }
  } else if (addr != NULL && addr->sa_family == AF_INET6 &&
             len >= (socklen_t)sizeof(struct sockaddr_in6)) {
    const struct sockaddr_in6* in6 = (const struct sockaddr_in6*)addr;
    if (IN6_IS_ADDR_UNSPECIFIED(&in6->sin6_addr)) {
      if (!have_v6) return refuse(AF_INET6);
      struct sockaddr_in6 bound = *in6;
      bound.sin6_addr = address_v6;
      return real_bind(fd, (const struct sockaddr*)&bound, sizeof bound);
    }
  }
  return real_bind(fd, addr, len);
}

int listen(int fd, int backlog) {
  pthread_once(&init_once, init);
  if (real_listen == NULL) {
    errno = ENOSYS;
    return -1;
  }
  /* A TCP socket that listens unbound gets the wildcard address and an ephemeral port from the
     kernel: bind it here instead. */
  struct sockaddr_storage local;
  socklen_t len = sizeof local;
  memset(&local, 0, sizeof local);
  if (getsockname(fd, (struct sockaddr*)&local, &len) == 0) {
    int unbound = 0;
    if (local.ss_family == AF_INET) {
      const struct sockaddr_in* in = (const struct sockaddr_in*)&local;
      unbound = in->sin_port == 0 && in->sin_addr.s_addr == htonl(INADDR_ANY);
    } else if (local.ss_family == AF_INET6) {
      const struct sockaddr_in6* in6 = (const struct sockaddr_in6*)&local;
      unbound = in6->sin6_port == 0 && IN6_IS_ADDR_UNSPECIFIED(&in6->sin6_addr);
    }
    if (unbound && bind(fd, (const struct sockaddr*)&local, len) != 0) return -1;
  }
  return real_listen(fd, backlog);
}
