# How each command of the docs' shell blocks is checked (tools/check-doc-commands.py, a check of
# `make test`, from the devel space, and again from the install space by tools/install-test.sh).
# The first entry whose `match` (a Python regex, searched in the command with its comment removed
# and its spaces squeezed) fits decides:
#   run     run it: exit `exit` (default 0) within `timeout` s (default 60); output matching `expect`
#   launch  every NAME:= is an argument the file declares, and `roslaunch --nodes PKG FILE ARGS`
#           resolves the file with them (no master)
#   long    run only by `tools/check-doc-commands.py --long` (make bench): minutes of work
#   skip    not run; `why` says why
# A documented command that no entry matches, and an entry that matches no command, fail the check.

# ---- the set-up this check runs inside
- match: '^make (demo|test)$'
  check: skip
  why: the whole set-up, build and test run, which is what CI runs
- match: '^source (build/devel|devel|/opt/walker)/setup\.bash$'
  check: skip
  why: the environment this check runs in (a sourced devel or install space)
- match: '^(cd ~/catkin_ws|sudo make -C walker deps|catkin_make )'
  check: skip
  why: a workspace set-up elsewhere (the README's own commands, make demo and make test, do it here)
- match: '^export ROS_IP=127\.0\.0\.1; unset ROS_HOSTNAME$'
  check: run
- match: '^export ROS_MASTER_URI=http://10\.42\.0\.1'
  check: skip
  why: the robot's network (an address this machine does not have)

# ---- quick commands: run
- match: '^rosmsg show walker_msgs/WalkerState$'
  check: run
  expect: 'float64 slope_rad'
- match: '^rosrun walker_(sim|analysis) walker_analysis limit-cycle --json$'
  check: run
  expect: '"period_s": 1\.310'
- match: '^(rosrun walker_analysis )?walker_section5_core --k 3$'
  check: run
  timeout: 120
  expect: '3 of 672 starts walk 60 steps(.|\n)*period 1\.744 s, step 0\.253 m'
- match: '^(rosrun walker_analysis )?walker_section5_core --k 7 --slope-deg 0 --heel-factor 1\.0$'
  check: run
  timeout: 120
- match: '^(rosrun walker_analysis )?walker_section5_core --model identified'
  check: run
  timeout: 120
- match: '^(rosrun walker_analysis )?walker_analysis section5 --k 3$'
  check: run
  timeout: 120
  expect: 'walking \(3 rows\)'
- match: '^(rosrun walker_analysis )?walker_analysis k-range --model identified'
  check: run
  timeout: 120

# ---- launch files: each resolves with the arguments the docs give
- match: '^roslaunch walker_description display\.launch( model:=uniform)?$'
  check: launch
- match: '^roslaunch walker_control common\.launch$'
  check: launch
- match: '^rosrun walker_ros_utils walker_roslaunch walker_sim walker_sim\.launch k:=99$'
  check: launch
- match: '^roslaunch walker_sim (walker_sim|record)\.launch'
  check: launch
- match: '^(rosrun walker_ros_utils walker_bound )?roslaunch walker_launch hardware\.launch'
  check: launch
- match: '^roslaunch walker_emulator hardware\.launch model:=uniform$'
  check: launch

# ---- long: minutes of work or a whole rostest
- match: '^(rosrun walker_analysis )?walker_analysis fit --model robot --k 7 .*--samples 2048'
  check: long
  timeout: 1800
- match: '^rostest walker_emulator hil_(section5|identified_k7)\.test$'
  check: long
  timeout: 300

# ---- needs what this machine has not got
- match: '^rosrun walker_description joint_state_gui$'
  check: skip
  why: a display and robot_description (display.launch starts it; checked above)
- match: '^rosrun walker_sim walker_demo$'
  check: skip
  why: a display, until Ctrl-C (make demo runs its headless form)
- match: '^rosrun walker_(sim|analysis) walker_bag_report /tmp/run\.bag$'
  check: skip
  why: needs the bag of the walk above it (the bag report's tests and make demo run it on one)
- match: '^rosrun dynamic_reconfigure dynparam set /walker_control|^rosservice call /walker|^rostopic echo /diagnostics$'
  check: skip
  why: needs a running walker (the rostests call every one of these services and set k live)
- match: '^rosrun walker_ros_utils walker_firewall apply'
  check: skip
  why: root and the robot's network interface (walker_firewall's tests run it in network namespaces)
- match: '^rosrun walker_emulator walker_emulator _link:=/tmp/walker_pty$'
  check: skip
  why: runs until stopped and needs robot_description (the HIL tests start the node)
