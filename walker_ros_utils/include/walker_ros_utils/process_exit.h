// walker_ros_utils/process_exit.h: the status a node's process exits with, set by the code that
// runs inside it (a nodelet that ends its run on an error) and returned by the process's main()
// after ros::spin(), so that roslaunch and walker_roslaunch see an error end as one. Defined in
// the library walker_ros_utils: the executable and the plugins it loads share one value.
#pragma once

namespace walker_ros_utils {

// The first non-zero status set is kept (the first error is the one that ended the run).
void setProcessExitStatus(int status);
int processExitStatus();

}  // namespace walker_ros_utils
