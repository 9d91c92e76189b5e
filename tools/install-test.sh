#!/usr/bin/env bash
# The install space on its own, as a robot runs it: `make install PREFIX=<temp>` (or, with
# --prefix DIR, an install space made already), then, in shells that have never seen the source
# or the devel space (env -i, PATH=/usr/bin:/bin, only DIR/setup.bash sourced, a temp working
# directory, ROS_HOME and ROS_LOG_DIR of their own, ROS_IP=127.0.0.1):
#   1. no installed file (text or binary) names the source tree or the build directory, and
#      neither does the environment setup.bash makes, and no test support header is installed;
#      the installed driver node loads no walker_sim or walker_emulator library and no Ceres (ldd);
#   2. rosrun walker_analysis walker_analysis limit-cycle --json: the uniform model's stable limit
#      cycle with its keys; --model robot (--theta3 true --k 6: a stable cycle) reads walker.urdf
#      from DIR/share/walker_description;
#   3. roslaunch walker_sim walker_sim.launch mode:=lockstep duration:=10: exit 0 after the
#      10 s of simulated time, with >= 10 steps, no fall and >= 9000 joint states;
#   4. roslaunch walker_launch hardware.launch emulated:=true model:=uniform (the README's "no
#      robot: walks"): /joint_states from walker_driver alone and 8 heel strikes of the emulated
#      robot (its ground truth) without a failure, within 90 s; then Ctrl-C (SIGINT);
#   5. every command of the docs' shell blocks, as docs/doc-commands.yaml says
#      (tools/check-doc-commands.py: the same check as make test's doc_commands, in the install space).
# Each roslaunch starts a master of its own on a free loopback port; when it has ended, no process
# started in the install space may be left running (else they are killed and the test fails).
#
#   tools/install-test.sh [--prefix DIR] [--keep]     (BUILD_DIR: the build tree, default build)
set -uo pipefail
cd "$(dirname "$0")/.."
root=$PWD
build_dir=$(cd "${BUILD_DIR:-build}" && pwd) || exit 1
prefix= keep=0
while [[ $# -gt 0 ]]; do
  case $1 in
    --prefix) prefix=$(cd "$2" && pwd) || exit 1; shift 2 ;;
    --keep) keep=1; shift ;;
    *) sed -n '2,22p' "$0" | sed 's/^# \?//' >&2; exit 2 ;;
  esac
done

start_s=$SECONDS
tmp=$(mktemp -d -t walker_install_test.XXXXXX)
mkdir -p "$tmp/home" "$tmp/ros_home" "$tmp/ros_log" "$tmp/work"
# Every process started in the install space carries $marker in its environment (roslaunch gives
# each node a process group of its own: the environment is what finds them all).
marker="WALKER_INSTALL_TEST=$tmp"
failed=0
fail() {
  echo "FAIL: $*"
  failed=1
}
pass() { echo "ok: $*"; }
cleanup() {
  stop_leftovers >/dev/null
  if [[ $keep -eq 1 || $failed -ne 0 ]]; then echo "(kept $tmp)"; else rm -rf "$tmp"; fi
}
trap cleanup EXIT

if [[ -z $prefix ]]; then
  prefix=$tmp/install
  echo "== make install PREFIX=$prefix"
  if ! make install BUILD_DIR="${BUILD_DIR:-build}" PREFIX="$prefix" >"$tmp/install.log" 2>&1; then
    tail -n 40 "$tmp/install.log"
    fail "make install PREFIX=$prefix failed"
    exit 1
  fi
  grep -E "^(==|Installed)" "$tmp/install.log"
fi
[[ -f $prefix/setup.bash ]] || { fail "$prefix/setup.bash does not exist"; exit 1; }

free_port() {
  /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}
# $tmp/in_install_space PORT COMMAND: COMMAND (a bash command line) in a clean environment with
# the install space sourced, in $tmp/work, its master at 127.0.0.1:PORT.
cat >"$tmp/in_install_space" <<EOF
#!/bin/bash
cd "$tmp/work" || exit 1
exec env -i HOME="$tmp/home" PATH=/usr/bin:/bin LANG=C.UTF-8 TERM=dumb "$marker" \\
  ROS_HOME="$tmp/ros_home" ROS_LOG_DIR="$tmp/ros_log" ROS_IP=127.0.0.1 \\
  ROS_MASTER_URI="http://127.0.0.1:\$1" \\
  bash --noprofile --norc -c 'source "\$1/setup.bash" && eval "\$2"' in_install_space "$prefix" "\$2"
EOF
chmod +x "$tmp/in_install_space"
in_install_space() { "$tmp/in_install_space" "$@"; }
# The processes of the install space still running (their pids).
still_running() { grep -lsxzF "$marker" /proc/[0-9]*/environ 2>/dev/null | cut -d/ -f3; }
stop_leftovers() {
  local pids
  pids=$(still_running)
  [[ -z $pids ]] && return 0
  ps -o pid=,args= -p "${pids//$'\n'/,}" | cut -c1-160
  kill -KILL $pids 2>/dev/null
  return 1
}

# start_launch PORT LOG ARGS: `roslaunch ARGS` in the install space, in the background (a session
# of its own: no terminal's Ctrl-C reaches it); its pid in $launch_pid.
start_launch() {
  local port=$1 log=$2
  shift 2
  setsid "$tmp/in_install_space" "$port" "exec roslaunch $*" >"$log" 2>&1 &
  launch_pid=$!
}
# end_launch WHAT LIMIT: waits up to LIMIT s for roslaunch to end; then SIGINT (Ctrl-C), and
# SIGKILL 30 s later. $launch_rc: its exit status; $launch_stopped: 1 if it had to be stopped.
# Fails if any process of the install space is left running.
end_launch() {
  local what=$1 limit=$2 tenths=0
  launch_stopped=0
  while kill -0 "$launch_pid" 2>/dev/null && ((tenths < limit * 10)); do
    sleep 0.1
    ((tenths += 1))
  done
  if kill -0 "$launch_pid" 2>/dev/null; then
    launch_stopped=1
    kill -INT "$launch_pid"
    tenths=0
    while kill -0 "$launch_pid" 2>/dev/null && ((tenths < 300)); do
      sleep 0.1
      ((tenths += 1))
    done
    kill -KILL "$launch_pid" 2>/dev/null
  fi
  wait "$launch_pid"
  launch_rc=$?
  if left=$(stop_leftovers); then pass "$what: ended, nothing left running"; else fail "$what left processes running (killed):"$'\n'"$left"; fi
}

echo "== 1. no path into $root or $build_dir"
# (An install space inside the tree, e.g. build/install, may name itself.)
names_tree() {
  local strings
  strings=$(LC_ALL=C tr -c '[:print:]' '\n' <"$1" | sed "s#$prefix##g" | grep -F -e "$root" -e "$build_dir")
  [[ -n $strings ]] && head -n 1 <<<"$strings"
}
hits=0
while IFS= read -r f; do
  if line=$(names_tree "$f"); then
    fail "$f names the tree: $(cut -c1-200 <<<"$line")"
    hits=1
  fi
done < <(grep -rlF -e "$root" -e "$build_dir" "$prefix" 2>/dev/null)
if [[ $hits -eq 0 ]]; then
  pass "no file of $(find "$prefix" -type f | wc -l) in $prefix names the source tree or the build directory"
fi
env_hits=$(in_install_space 0 env | sed "s#$prefix##g" | grep -F -e "$root" -e "$build_dir")
if [[ -n $env_hits ]]; then fail "the install space's environment names the tree: $env_hits"; else pass "the environment of $prefix/setup.bash names neither"; fi
# Test support is the workspace's, not installed API.
support=$(find "$prefix/include" \( -name param_table_checks.h -o -name temp_dir.h \) 2>/dev/null)
if [[ -n $support ]]; then fail "test support installed as API: $support"; else pass "no test support header installed (param_table_checks.h, temp_dir.h)"; fi
# The robot's PC runs the driver: no simulator (walker_emulator has the emulated robot), no Ceres.
driver_node=$prefix/lib/walker_driver/walker_driver_node
if ! loaded=$(in_install_space 0 "ldd '$driver_node'" 2>&1); then
  fail "ldd $driver_node: $loaded"
elif sim=$(grep -oE 'lib(walker_sim|walker_emulator|ceres|glog)[^ ]*' <<<"$loaded"); then
  fail "the installed driver node loads $(paste -sd' ' <<<"$sim")"
else
  pass "the installed driver node loads $(grep -c . <<<"$loaded") shared libraries (ldd), none of walker_sim, walker_emulator, Ceres, glog"
fi

echo "== 2. walker_analysis limit-cycle --json"
check_json='
import json, sys
want = sys.argv[1]
d = json.load(sys.stdin)
keys = ["found", "stable", "period_s", "step_length_m", "velocity_mps", "floquet_multipliers", "floquet_multipliers_abs", "fixed_point", "model", "provenance"]
missing = [k for k in keys if k not in d]
if missing:
    sys.exit("keys missing: %s" % missing)
if not (d["found"] and d["stable"] and d["period_s"] > 0.5 and d["step_length_m"] > 0.05):
    sys.exit("no stable limit cycle: found %s, stable %s, period %s s, failure %s" % (d["found"], d["stable"], d["period_s"], d.get("failure")))
if want not in d["model"]["name"]:
    sys.exit("model %r is not from %s" % (d["model"]["name"], want))
print("%s: period %.4f s, step %.4f m, %.4f m/s, |multipliers| < 1" % (d["model"]["name"], d["period_s"], d["step_length_m"], d["velocity_mps"]))
'
for args in "|uniform (Table 1" "--model robot --theta3 true --k 6|$prefix/share/walker_description/urdf/walker.urdf"; do
  extra=${args%%|*} want=${args#*|} msg=
  if out=$(in_install_space 0 "timeout 120 rosrun walker_analysis walker_analysis limit-cycle --json $extra" 2>"$tmp/analysis.err") &&
    msg=$(/usr/bin/python3 -c "$check_json" "$want" <<<"$out" 2>&1); then
    pass "walker_analysis limit-cycle --json $extra: $msg"
  else
    fail "walker_analysis limit-cycle --json $extra: ${msg:-$(cat "$tmp/analysis.err")}"
  fi
done

echo "== 3. roslaunch walker_sim walker_sim.launch mode:=lockstep duration:=10"
log=$tmp/lockstep.log
start_launch "$(free_port)" "$log" walker_sim walker_sim.launch mode:=lockstep duration:=10
end_launch "walker_sim.launch mode:=lockstep duration:=10" 180
line=$(sed 's/\x1b\[[0-9;]*m//g' "$log" | grep -o 'duration 10 s of simulated time reached after .*' | head -1)
if [[ $launch_stopped -ne 0 || $launch_rc -ne 0 ]]; then
  tail -n 30 "$log"
  fail "roslaunch walker_sim walker_sim.launch mode:=lockstep duration:=10: exit status $launch_rc$( ((launch_stopped)) && echo ", stopped after 180 s")"
elif [[ $line =~ after\ ([0-9]+)\ steps\ in\ this\ walk,\ ([0-9]+)\ falls,\ ([0-9]+)\ joint\ states ]] &&
  ((BASH_REMATCH[1] >= 10 && BASH_REMATCH[2] == 0 && BASH_REMATCH[3] >= 9000)); then
  pass "lockstep, exit 0: $line"
else
  tail -n 30 "$log"
  fail "lockstep: not 10 s with >= 10 steps, no fall, >= 9000 joint states: '${line:-no duration line}'"
fi

echo "== 4. roslaunch walker_launch hardware.launch emulated:=true"
# Counts /joint_states (and who publishes them) and the emulated robot's heel strikes and
# failures (its ground truth, which the driver never sees) until STEPS heel strikes or LIMIT s.
cat >"$tmp/work/watch_walk.py" <<'EOF'
import sys, time
import rosgraph, rospy
from sensor_msgs.msg import JointState
from walker_msgs.msg import GaitEvent
steps, limit = int(sys.argv[1]), float(sys.argv[2])
deadline = time.monotonic() + limit
while not rosgraph.Master("/install_test").is_online():
    if time.monotonic() > deadline:
        sys.exit("no master within %.0f s" % limit)
    time.sleep(0.1)
rospy.init_node("install_test_watch", anonymous=True, disable_signals=True)
seen = {"heel": 0, "joints": 0, "publishers": set(), "failures": []}
failures = {GaitEvent.SCUFF, GaitEvent.FALL_FORWARD, GaitEvent.FALL_BACKWARD, GaitEvent.FOOT_DID_NOT_LIFT, GaitEvent.STEP_TIMEOUT, GaitEvent.INTEGRATION_FAILED}
def on_joints(m):
    seen["joints"] += 1
    seen["publishers"].add(m._connection_header["callerid"])
def on_event(m):
    if m.type == GaitEvent.HEEL_STRIKE:
        seen["heel"] += 1
    elif m.type in failures:
        seen["failures"].append("%d (%s) in step %d" % (m.type, m.description, m.step_index))
rospy.Subscriber("/joint_states", JointState, on_joints, queue_size=1000)
rospy.Subscriber("/walker_emulator/gait_event", GaitEvent, on_event, queue_size=100)
start = time.monotonic()
while time.monotonic() < deadline and not seen["failures"] and (seen["heel"] < steps or seen["joints"] < 1000):
    time.sleep(0.05)
print("%d heel strikes, %d /joint_states from %s in %.1f s; failures: %s" % (seen["heel"], seen["joints"], ", ".join(sorted(seen["publishers"])) or "nobody", time.monotonic() - start, ", ".join(seen["failures"]) or "none"))
ok = seen["heel"] >= steps and seen["joints"] >= 1000 and not seen["failures"] and seen["publishers"] == {"/walker_driver"}
sys.exit(0 if ok else 1)
EOF
port=$(free_port)
log=$tmp/hardware.log
start_launch "$port" "$log" walker_launch hardware.launch emulated:=true model:=uniform
if msg=$(in_install_space "$port" "timeout -k 10 120 python3 watch_walk.py 8 90" 2>&1); then
  pass "hardware.launch emulated:=true model:=uniform: $msg"
else
  sed 's/\x1b\[[0-9;]*m//g' "$log" | grep -v '^ \* /' | tail -n 30
  fail "hardware.launch emulated:=true model:=uniform: $msg"
fi
kill -INT "$launch_pid" 2>/dev/null
end_launch "hardware.launch" 30

echo "== 5. the documented commands"
# As the devel space's doc_commands check, with the install space alone (the script and the docs
# it reads are the tree's; the commands run in the install space's environment).
if msg=$(in_install_space 0 "/usr/bin/python3 '$root/tools/check-doc-commands.py' --docs-root '$root'" 2>&1); then
  pass "the documented commands: $(tail -n 1 <<<"$msg")"
else
  grep -A15 '^FAIL' <<<"$msg" | head -n 60
  fail "the documented commands: $(tail -n 1 <<<"$msg")"
fi
if left=$(stop_leftovers); then :; else fail "the documented commands left processes running (killed):"$'\n'"$left"; fi

echo "install test: $((SECONDS - start_s)) s"
[[ $failed -eq 0 ]]
