#!/usr/bin/env bash
# hostname-check.sh [PACKAGE TEST...]: the suite's tests do not depend on the machine's hostname.
# Runs rostests (default: walker_sim bad_parameters.test, a short one with rostest's own master,
# roscpp and rospy nodes) in a private UTS namespace whose hostname does not resolve, as in many
# containers, with the environment the caller gives them: run by tools/run-tests.sh after it
# pinned every test to loopback (ROS_IP=127.0.0.1, no ROS_HOSTNAME). Without that pinning rostest
# fails there with "Unable to contact my own server". The rostests' own results go to a temporary
# directory (run-tests.sh counts this check as one test case).
# Needs root (unshare --uts) and the built workspace sourced; exits 0 with a message when it cannot
# make the namespace.
set -uo pipefail
if [[ $# -eq 0 ]]; then set -- walker_sim bad_parameters.test; fi
package=$1
shift
name="walker-unresolvable-$$-$RANDOM.invalid"

if ! unshare --uts true 2>/dev/null; then
  echo "hostname-check: cannot make a UTS namespace here (needs root: unshare --uts); not run"
  exit 0
fi
if getent hosts "$name" >/dev/null 2>&1; then
  echo "hostname-check: $name resolves here; cannot test an unresolvable hostname"
  exit 1
fi
echo "hostname-check: ROS_IP=${ROS_IP:-(unset)} ROS_HOSTNAME=${ROS_HOSTNAME:-(unset)} ROS_MASTER_URI=${ROS_MASTER_URI:-(unset)}"

results=$(mktemp -d -t walker_hostname_check.XXXXXX)
trap 'rm -rf "$results"' EXIT
failed=0
for test in "$@"; do
  echo "== rostest $package $test with the hostname $name"
  # shellcheck disable=SC2016
  if ! unshare --uts bash -c 'hostname "$1" && echo "hostname: $(hostname)" && shift &&
        exec rostest --results-base-dir "$1" "$2" "$3"' _ "$name" "$results" "$package" "$test"; then
    echo "hostname-check: rostest $package $test FAILED with an unresolvable hostname"
    failed=1
  fi
done
[[ $failed -eq 0 ]] && echo "hostname-check: passed"
exit $failed
