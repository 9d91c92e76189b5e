#!/usr/bin/env bash
# Builds a libFuzzer target of the walker suite with clang++ (-fsanitize=fuzzer,address,undefined)
# and runs it: the walker_driver protocol decoder (fuzz/fuzz_decoder.cpp), the ROS messages
# the nodes accept (fuzz/fuzz_messages.cpp: HipTorque, JointState, Reset requests, reconfigure
# values through the simulator's and the controller's checks), or the bounds every guarded
# subscription checks on a message's bytes before it is built (fuzz/fuzz_bounds.cpp).
#
#   fuzz_decoder.sh [SECONDS] [options] [-- extra libFuzzer arguments]
#
#   SECONDS          how long to fuzz (default 60)
#   --target T       decoder (default), messages or bounds
#   --devel-include D  messages, bounds: the devel space's include directory (the generated messages)
#   --runs N         stop after N executions instead (the test uses this)
#   --seed N         libFuzzer's random seed (default: random)
#   --dir DIR        build and corpus directory (default /tmp/walker_driver_fuzz)
#   --cxx CXX        clang++ to use (default: clang++)
#   --fresh-corpus   start from the seed corpus only (reproducible runs)
#   --build-only     build the fuzzer and the seeds, do not run
#   --junit FILE     write a JUnit XML result (for catkin run_tests / ctest)
#
# The corpus grows in DIR/corpus across runs; crashes are written to DIR/artifacts/.
# Reproduce a crash with: DIR/fuzz_decoder DIR/artifacts/crash-...
set -euo pipefail

pkg_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds=60
runs=""
seed=""
dir="/tmp/walker_driver_fuzz"
cxx="${CXX_FUZZ:-clang++}"
fresh=0
target=decoder
devel_include=""
build_only=0
junit=""
extra=()

while [[ $# -gt 0 ]]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --target) target="$2"; shift 2 ;;
    --devel-include) devel_include="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --dir) dir="$2"; shift 2 ;;
    --cxx) cxx="$2"; shift 2 ;;
    --fresh-corpus) fresh=1; shift ;;
    --build-only) build_only=1; shift ;;
    --junit) junit="$2"; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,22p' "${BASH_SOURCE[0]}"; exit 0 ;;
    [0-9]*) seconds="$1"; shift ;;
    *) echo "fuzz_decoder.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done

root_dir="$(cd "${pkg_dir}/.." && pwd)"
case "${target}" in
  decoder)
    sources=(
      "${pkg_dir}/src/cobs.cpp"
      "${pkg_dir}/src/crc16.cpp"
      "${pkg_dir}/src/decoder.cpp"
      "${pkg_dir}/src/protocol.cpp"
    )
    headers=("${pkg_dir}"/include/walker_driver/*.h "${pkg_dir}/fuzz/make_seed_corpus.cpp"
             "${pkg_dir}/test/example_frames.h")
    flags=(-I"${pkg_dir}/include")
    libs=()
    max_len=512
    ;;
  messages)
    if [[ -z "${devel_include}" || ! -d "${devel_include}/walker_msgs" ]]; then
      echo "fuzz_decoder.sh: --target messages needs --devel-include DIR (the generated walker_msgs headers)" >&2
      exit 2
    fi
    sources=(
      "${root_dir}/walker_control/src/joint_plausibility.cpp"
      "${root_dir}/walker_control/src/self_excitation_law.cpp"
      "${root_dir}/walker_control/src/xml_limits.cpp"
      "${root_dir}/walker_control/src/ros/controller_logic.cpp"
      "${root_dir}/walker_control/src/ros/joint_state_reader.cpp"
      "${root_dir}/walker_sim/src/nodes/command_checks.cpp"
      "${root_dir}"/walker_sim/src/*.cpp  # the core (and its URDF loader)
    )
    headers=("${root_dir}"/walker_control/include/walker_control/*.h
             "${root_dir}"/walker_control/include/walker_control/ros/*.h
             "${root_dir}"/walker_ros_utils/include/walker_ros_utils/*.h
             "${root_dir}"/walker_sim/include/walker_sim/*.h "${root_dir}"/walker_sim/include/walker_sim/ros/*.h)
    flags=(-I"${root_dir}/walker_control/include" -I"${root_dir}/walker_ros_utils/include"
           -I"${root_dir}/walker_sim/include"
           -I"${devel_include}" -I/usr/include/eigen3)
    libs=(-lrostime -lroscpp_serialization -lurdfdom_model -lconsole_bridge)
    max_len=1024
    ;;
  bounds)
    if [[ -z "${devel_include}" || ! -d "${devel_include}/walker_msgs" ]]; then
      echo "fuzz_decoder.sh: --target bounds needs --devel-include DIR (the generated walker_msgs headers)" >&2
      exit 2
    fi
    sources=("${root_dir}/walker_ros_utils/src/message_bounds.cpp")
    headers=("${root_dir}"/walker_ros_utils/include/walker_ros_utils/message_bounds.h)
    flags=(-I"${root_dir}/walker_ros_utils/include" -I"${devel_include}")
    libs=(-lrostime -lroscpp_serialization)
    max_len=4200
    ;;
  *) echo "fuzz_decoder.sh: unknown --target '${target}' (decoder, messages or bounds)" >&2; exit 2 ;;
esac
fuzzer="${dir}/fuzz_${target}"
seeder="${dir}/make_seed_corpus"
mkdir -p "${dir}"

if ! command -v "${cxx}" >/dev/null 2>&1; then
  echo "fuzz_decoder.sh: ${cxx} not found; install clang (and libclang-rt-dev) to fuzz" >&2
  exit 2
fi

# Rebuild when a source or header is newer than the binary.
needs_build() {
  local out="$1"; shift
  [[ -x "${out}" ]] || return 0
  local f
  for f in "$@"; do
    [[ "${f}" -nt "${out}" ]] && return 0
  done
  return 1
}

all_inputs=("${sources[@]}" "${headers[@]}" "${pkg_dir}/fuzz/fuzz_${target}.cpp" "${BASH_SOURCE[0]}")
if needs_build "${fuzzer}" "${all_inputs[@]}"; then
  echo "fuzz_decoder.sh: building ${fuzzer}"
  "${cxx}" -std=c++17 -O1 -g -fno-omit-frame-pointer \
    -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
    "${flags[@]}" "${sources[@]}" "${pkg_dir}/fuzz/fuzz_${target}.cpp" "${libs[@]+"${libs[@]}"}" \
    -o "${fuzzer}.tmp"
  mv "${fuzzer}.tmp" "${fuzzer}"
fi
rm -rf "${dir}/seeds"
mkdir -p "${dir}/seeds"
if [[ ${target} == decoder ]]; then
  if needs_build "${seeder}" "${all_inputs[@]}"; then
    "${cxx}" -std=c++17 -O1 "${flags[@]}" "${sources[@]}" \
      "${pkg_dir}/fuzz/make_seed_corpus.cpp" -o "${seeder}.tmp"
    mv "${seeder}.tmp" "${seeder}"
  fi
  "${seeder}" "${dir}/seeds"
else
  WALKER_FUZZ_SEEDS="${dir}/seeds" "${fuzzer}"
fi
[[ ${build_only} -eq 1 ]] && exit 0

if [[ ${fresh} -eq 1 ]]; then
  rm -rf "${dir}/corpus"
fi
mkdir -p "${dir}/corpus" "${dir}/artifacts"

args=(-print_final_stats=1 -artifact_prefix="${dir}/artifacts/" -max_len="${max_len}")
if [[ -n "${runs}" ]]; then
  args+=(-runs="${runs}" -max_total_time=300)
else
  args+=(-max_total_time="${seconds}")
fi
[[ -n "${seed}" ]] && args+=(-seed="${seed}")
args+=("${extra[@]+"${extra[@]}"}")

log="${dir}/fuzz.log"
echo "fuzz_decoder.sh: ${fuzzer} ${args[*]} ${dir}/corpus ${dir}/seeds"
touch "${dir}/.run_start"
start=$(date +%s.%N)
set +e
"${fuzzer}" "${args[@]}" "${dir}/corpus" "${dir}/seeds" >"${log}" 2>&1
rc=$?
set -e
elapsed=$(awk -v s="${start}" -v e="$(date +%s.%N)" 'BEGIN { printf "%.1f", e - s }')

stat() { sed -n "s/^stat::$1: *//p" "${log}" | tail -n 1; }
execs=$(stat number_of_executed_units)
rate=$(stat average_exec_per_sec)
corpus_files=$(find "${dir}/corpus" -type f | wc -l)
last_status=$(grep -E '^#[0-9]+' "${log}" | tail -n 1 || true)
crashes=$(find "${dir}/artifacts" -type f -newer "${dir}/.run_start" | wc -l)

if [[ ${rc} -eq 0 ]]; then
  verdict="ok"
else
  verdict="FAILED (exit ${rc})"
fi
echo "fuzz_${target}: ${verdict}: ${execs:-?} execs in ${elapsed} s (${rate:-?} exec/s), corpus ${corpus_files} files, ${crashes} artifact(s) in ${dir}/artifacts"
echo "fuzz_${target}: last status: ${last_status}"
if [[ ${rc} -ne 0 ]]; then
  tail -n 40 "${log}"
fi

if [[ -n "${junit}" ]]; then
  mkdir -p "$(dirname "${junit}")"
  escape() { sed -e 's/&/\&amp;/g' -e 's/</\&lt;/g' -e 's/>/\&gt;/g' -e 's/"/\&quot;/g'; }
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    failures=0
    [[ ${rc} -ne 0 ]] && failures=1
    echo "<testsuite name=\"walker_driver_fuzz_${target}\" tests=\"1\" failures=\"${failures}\" errors=\"0\" time=\"${elapsed}\">"
    echo "  <testcase classname=\"walker_driver.fuzz\" name=\"${target}\" time=\"${elapsed}\">"
    if [[ ${rc} -ne 0 ]]; then
      echo "    <failure message=\"libFuzzer exited with ${rc}\">"
      tail -n 60 "${log}" | escape
      echo "    </failure>"
    fi
    echo "    <system-out>$(echo "${execs:-?} execs, ${rate:-?} exec/s, corpus ${corpus_files} files" | escape)</system-out>"
    echo "  </testcase>"
    echo "</testsuite>"
  } >"${junit}"
fi
exit ${rc}
