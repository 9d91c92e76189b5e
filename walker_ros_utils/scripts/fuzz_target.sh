#!/usr/bin/env bash
# Builds one libFuzzer target of the walker suite with clang++ (-fsanitize=fuzzer,address,undefined)
# and runs it. Each package declares its targets beside the checks they fuzz, with
# walker_add_fuzz_test() (cmake/walker_fuzz-extras.cmake), which calls this script:
#   walker_driver     decoder   the protocol decoder (fuzz/fuzz_decoder.cpp)
#   walker_ros_utils  bounds    the bounds every guarded subscription checks on a message's bytes
#                               before it is built (fuzz/fuzz_bounds.cpp)
#   walker_sim        commands  HipTorque commands and Reset requests through the simulator's checks
#                               (fuzz/fuzz_sim_commands.cpp)
#   walker_control    inputs    JointState messages and reconfigure values through the controller's
#                               checks (fuzz/fuzz_controller_inputs.cpp)
# `make -C build help | grep fuzz` lists the targets; the command a test runs is in its CMake (a
# target's build prints it too), and the same command with SECONDS fuzzes longer.
#
#   fuzz_target.sh [SECONDS] --name NAME --fuzzer SRC [options] [-- extra libFuzzer arguments]
#
#   SECONDS          how long to fuzz (default 60)
#   --name NAME      the target's name (the binary is DIR/fuzz_NAME)
#   --package P      the package it belongs to (the JUnit result's suite: P_fuzz_NAME)
#   --fuzzer SRC     the file with LLVMFuzzerTestOneInput
#   --source SRC     a source compiled with it (repeatable)
#   -I DIR           an include directory (repeatable; a directory outside /usr is a dependency:
#                    a header in it newer than the binary rebuilds it)
#   --lib L          a library to link, as -lL (repeatable)
#   --max-len N      libFuzzer's -max_len (default 1024)
#   --seeder SRC     a program that writes the seed corpus to the directory it is given; without
#                    one the fuzzer itself writes it when WALKER_FUZZ_SEEDS=DIR is set
#   --runs N         stop after N executions instead (the tests use this)
#   --seed N         libFuzzer's random seed (default: random)
#   --dir DIR        build and corpus directory (default /tmp/walker_fuzz_NAME)
#   --cxx CXX        clang++ to use (default: clang++)
#   --fresh-corpus   start from the seed corpus only (reproducible runs)
#   --build-only     build the fuzzer and the seeds, do not run
#   --junit FILE     write a JUnit XML result (for catkin run_tests / ctest)
#
# The corpus grows in DIR/corpus across runs; crashes are written to DIR/artifacts/.
# Reproduce a crash with: DIR/fuzz_NAME DIR/artifacts/crash-...
set -euo pipefail

seconds=60
runs=""
seed=""
dir=""
cxx="${CXX_FUZZ:-clang++}"
fresh=0
target=""
package=walker
fuzzer_source=""
seeder_source=""
sources=()
flags=()
libs=()
header_dirs=()
max_len=1024
build_only=0
junit=""
extra=()

while [[ $# -gt 0 ]]; do
  case "$1" in
    --name) target="$2"; shift 2 ;;
    --package) package="$2"; shift 2 ;;
    --fuzzer) fuzzer_source="$2"; shift 2 ;;
    --source) sources+=("$2"); shift 2 ;;
    -I) flags+=(-I"$2"); [[ $2 == /usr/* ]] || header_dirs+=("$2"); shift 2 ;;
    --lib) libs+=(-l"$2"); shift 2 ;;
    --max-len) max_len="$2"; shift 2 ;;
    --seeder) seeder_source="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --dir) dir="$2"; shift 2 ;;
    --cxx) cxx="$2"; shift 2 ;;
    --fresh-corpus) fresh=1; shift ;;
    --build-only) build_only=1; shift ;;
    --junit) junit="$2"; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,37p' "${BASH_SOURCE[0]}"; exit 0 ;;
    [0-9]*) seconds="$1"; shift ;;
    *) echo "fuzz_target.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
if [[ -z ${target} || -z ${fuzzer_source} ]]; then
  echo "fuzz_target.sh: --name and --fuzzer are required (see --help)" >&2
  exit 2
fi
[[ -n ${dir} ]] || dir="/tmp/walker_fuzz_${target}"

fuzzer="${dir}/fuzz_${target}"
seeder="${dir}/seed_corpus_${target}"
mkdir -p "${dir}"

if ! command -v "${cxx}" >/dev/null 2>&1; then
  echo "fuzz_target.sh: ${cxx} not found; install clang (and libclang-rt-dev) to fuzz" >&2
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

headers=()
if [[ ${#header_dirs[@]} -gt 0 ]]; then
  mapfile -t headers < <(find "${header_dirs[@]}" -name '*.h' 2>/dev/null)
fi
all_inputs=("${sources[@]+"${sources[@]}"}" "${headers[@]+"${headers[@]}"}" "${fuzzer_source}"
            ${seeder_source:+"${seeder_source}"} "${BASH_SOURCE[0]}")
if needs_build "${fuzzer}" "${all_inputs[@]}"; then
  echo "fuzz_target.sh: building ${fuzzer}"
  "${cxx}" -std=c++17 -O1 -g -fno-omit-frame-pointer \
    -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
    "${flags[@]+"${flags[@]}"}" "${sources[@]+"${sources[@]}"}" "${fuzzer_source}" \
    "${libs[@]+"${libs[@]}"}" -o "${fuzzer}.tmp"
  mv "${fuzzer}.tmp" "${fuzzer}"
fi
rm -rf "${dir}/seeds"
mkdir -p "${dir}/seeds"
if [[ -n ${seeder_source} ]]; then
  if needs_build "${seeder}" "${all_inputs[@]}"; then
    "${cxx}" -std=c++17 -O1 "${flags[@]+"${flags[@]}"}" "${sources[@]+"${sources[@]}"}" \
      "${seeder_source}" "${libs[@]+"${libs[@]}"}" -o "${seeder}.tmp"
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
echo "fuzz_target.sh: ${fuzzer} ${args[*]} ${dir}/corpus ${dir}/seeds"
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
    echo "<testsuite name=\"${package}_fuzz_${target}\" tests=\"1\" failures=\"${failures}\" errors=\"0\" time=\"${elapsed}\">"
    echo "  <testcase classname=\"${package}.fuzz\" name=\"${target}\" time=\"${elapsed}\">"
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
