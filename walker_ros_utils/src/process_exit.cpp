#include "walker_ros_utils/process_exit.h"

#include <atomic>

namespace walker_ros_utils {
namespace {
std::atomic<int> g_exit_status{0};
}

void setProcessExitStatus(int status) {
  int expected = 0;
  if (status != 0) g_exit_status.compare_exchange_strong(expected, status);
}

int processExitStatus() { return g_exit_status.load(); }

}  // namespace walker_ros_utils
