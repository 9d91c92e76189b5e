#!/usr/bin/env bash
# Body of `make test` (after the build): builds the tests, runs every check and test, and ends
# with the summary line "N passed, N failed". Exit status 1 if anything failed.
#
# Checks, each a JUnit result under $BUILD_DIR/test_results/ (read by catkin_test_results):
#   walker_checks/  format-check (clang-format), catkin_lint on every package, package_graph (no
#                   dependency cycle, every launch file roslaunch-checked), hostname_check
#                   (a rostest under an unresolvable hostname: tools/hostname-check.sh),
#                   ros_free_links (the ROS-free libraries' binaries, link lines and exported
#                   config carry no roscpp, nodelet, rosbag, tf2; the driver node loads no
#                   simulator and no Ceres, the simulation nodelet no Ceres (ldd);
#                   tools/check-ros-free-links.py),
#                   install_test (make install into a temporary prefix, then the install space
#                   alone: tools/install-test.sh), doc_commands (every command of the docs' shell
#                   blocks as docs/doc-commands.yaml says: tools/check-doc-commands.py)
#   <package>/      the packages' catkin tests (gtest, rosunit, roslaunch-check, rostest)
set -uo pipefail
cd "$(dirname "$0")/.."
root=$PWD
build_dir=${BUILD_DIR:-build}
jobs=${JOBS:-2}
results="$build_dir/test_results"
checks="$results/walker_checks"
junit=("$root/tools/junit_case.py")

# Tests never use ~/.ros: a private ROS_HOME / ROS_LOG_DIR unless the caller chose them.
own_tmp=
if [[ -z ${ROS_HOME:-} || -z ${ROS_LOG_DIR:-} ]]; then
  own_tmp=$(mktemp -d -t walker_test.XXXXXX)
  export ROS_HOME=${ROS_HOME:-$own_tmp/ros_home} ROS_LOG_DIR=${ROS_LOG_DIR:-$own_tmp/ros_log}
fi
mkdir -p "$ROS_HOME" "$ROS_LOG_DIR"
unset ROS_MASTER_URI  # tests start their own masters on their own ports
# Every master and node of the tests is on loopback, whatever the machine's network and hostname
# (a hostname that does not resolve, as in many containers, would otherwise break every rostest:
# "Unable to contact my own server"). Checked by hostname_check below.
export ROS_IP=127.0.0.1
unset ROS_HOSTNAME ROS_IPV6 WALKER_BIND_ADDRESS

# Packages left out of the build (make SKIP_PACKAGES=...) are left out of the checks too.
read -r -a skip_packages <<<"${SKIP_PACKAGES//;/ }"
is_skipped() {
  local p
  for p in "${skip_packages[@]}"; do [[ $p == "$1" ]] && return 0; done
  return 1
}
package_name() {
  sed -n 's:.*<name>[[:space:]]*\([^<[:space:]]*\)[[:space:]]*</name>.*:\1:p' "$1" | head -1
}
mapfile -t package_xmls < <(find . \( -path "./$build_dir" -o -path ./.git \) -prune -o -name package.xml -print | sort)
format_skip=()
for pkg_xml in "${package_xmls[@]}"; do
  if is_skipped "$(package_name "$pkg_xml")"; then format_skip+=("$(dirname "$pkg_xml")"); fi
done
if [[ ${#skip_packages[@]} -gt 0 ]]; then
  echo "== SKIP_PACKAGES: not building or checking ${skip_packages[*]}"
fi

rm -rf "$results"
mkdir -p "$checks"
step_failed=0

echo "== building the tests"
# -k: a package whose tests do not build does not keep the others' tests from running.
if ! "${junit[@]}" "$checks/build_tests.xml" walker_checks build_tests -- \
    cmake --build "$build_dir" --target tests -- -k -j"$jobs"; then
  step_failed=1
fi

echo "== format-check"
FORMAT_SKIP_DIRS="${format_skip[*]}" \
  "${junit[@]}" "$checks/format_check.xml" walker_checks format_check -- tools/format.sh --check

echo "== catkin_lint"
lint_summary=()
for pkg_xml in "${package_xmls[@]}"; do
  dir=$(dirname "$pkg_xml")
  name=$(package_name "$pkg_xml")
  if is_skipped "$name"; then continue; fi
  log="$checks/catkin_lint_$name.log"
  "${junit[@]}" "$checks/catkin_lint_$name.xml" walker_checks "catkin_lint_$name" -- \
    catkin_lint -W2 --offline --color never --package-path "$root" "$dir" >"$log" 2>&1
  cat "$log"
  lint_summary+=("$name: $(grep -c ': error: ' "$log") errors, $(grep -c ': warning: ' "$log") warnings, $(grep -c ': notice: ' "$log") notices")
done
printf '  %s\n' "${lint_summary[@]}"

echo "== package_graph"
# No dependency cycle among the packages (build, exec or test), every launch file roslaunch-checked.
"${junit[@]}" "$checks/package_graph.xml" walker_checks package_graph -- /usr/bin/python3 tools/check-package-graph.py

echo "== ros_free_links"
# The ROS-free libraries link no ROS (readelf -d, their link lines, the exported config); the
# simulation nodelet no Ceres; the driver node loads no simulator and no Ceres (ldd). Needs every
# package.
if [[ ${#skip_packages[@]} -eq 0 ]]; then
  "${junit[@]}" "$checks/ros_free_links.xml" walker_checks ros_free_links -- \
    /usr/bin/python3 tools/check-ros-free-links.py "$build_dir"
else
  echo "skipped: SKIP_PACKAGES is set"
fi

echo "== doc_commands"
# Every command of the docs' shell blocks, from the devel space, as docs/doc-commands.yaml says
# (run with its exit status and figure, a launch file's arguments resolved, long or skipped).
if [[ ${#skip_packages[@]} -eq 0 ]]; then
  (set +u && source "$build_dir/devel/setup.bash" && cd "$(mktemp -d)" &&
    "${junit[@]}" "$checks/doc_commands.xml" walker_checks doc_commands -- \
      /usr/bin/python3 "$root/tools/check-doc-commands.py" --docs-root "$root")
else
  echo "skipped: SKIP_PACKAGES is set"
fi

echo "== catkin run_tests"
# Package by package (run_tests_<package>), so one package's broken test build does not hide
# the others' results. -j1: rostests share rostest's default master port.
mapfile -t run_targets < <(cmake --build "$build_dir" --target help 2>/dev/null |
  sed -n 's/^\.\.\. \(run_tests_[A-Za-z0-9_]*\)$/\1/p')
for pkg_xml in "${package_xmls[@]}"; do
  name=$(package_name "$pkg_xml")
  if is_skipped "$name"; then continue; fi
  target="run_tests_$name"
  printf '%s\n' "${run_targets[@]}" | grep -qx "$target" || continue
  echo "-- $target"
  if ! "${junit[@]}" "$checks/$target.xml" walker_checks "$target" -- \
      cmake --build "$build_dir" --target "$target" -- -k -j1; then
    step_failed=1
  fi
done

echo "== hostname_check"
# One rostest again, in a UTS namespace with a hostname that does not resolve.
if ! is_skipped walker_sim; then
  (set +u && source "$build_dir/devel/setup.bash" &&
    "${junit[@]}" "$checks/hostname_check.xml" walker_checks hostname_check -- tools/hostname-check.sh)
fi

echo "== install_test"
# make install into a temporary prefix; there, with nothing of the source or devel space, the
# analysis tool, a lockstep walk and the emulated hardware walk. Needs every package.
if [[ ${#skip_packages[@]} -eq 0 ]]; then
  BUILD_DIR=$build_dir JOBS=$jobs \
    "${junit[@]}" "$checks/install_test.xml" walker_checks install_test -- tools/install-test.sh
else
  echo "skipped: SKIP_PACKAGES is set"
fi

echo "== catkin_test_results"
summary_out=$(catkin_test_results --verbose "$results" 2>&1)
echo "$summary_out"
line=$(grep -E '^Summary: [0-9]+ tests' <<<"$summary_out" | tail -1)
if [[ $line =~ ^Summary:\ ([0-9]+)\ tests,\ ([0-9]+)\ errors,\ ([0-9]+)\ failures,\ ([0-9]+)\ skipped ]]; then
  total=${BASH_REMATCH[1]} errors=${BASH_REMATCH[2]} failures=${BASH_REMATCH[3]} skipped=${BASH_REMATCH[4]}
else
  echo "could not read catkin_test_results' summary" >&2
  total=0 errors=1 failures=0 skipped=0
fi
failed=$((errors + failures))
passed=$((total - failed - skipped))

echo "test results: $root/$results (screenshots: $root/$results/walker_description/screenshots)"
if [[ -n $own_tmp ]]; then
  if [[ $failed -eq 0 ]]; then rm -rf "$own_tmp"; else echo "ROS logs: $ROS_LOG_DIR"; fi
fi
if [[ $skipped -gt 0 ]]; then
  echo "$passed passed, $failed failed, $skipped skipped"
else
  echo "$passed passed, $failed failed"
fi
[[ $failed -eq 0 && $step_failed -eq 0 ]]
