#!/usr/bin/env bash
# clang-format over every C++ file of the tree (build/ and .git/ excluded).
#   tools/format.sh          rewrite the files in place
#   tools/format.sh --check  list the files that are not formatted; exit 1 if any
set -euo pipefail
cd "$(dirname "$0")/.."
clang_format=${CLANG_FORMAT:-clang-format}

# FORMAT_SKIP_DIRS: space-separated directories to leave out (e.g. packages not built).
prune=(-path ./build -o -path "./${BUILD_DIR:-build}" -o -path ./.git)
for d in ${FORMAT_SKIP_DIRS:-}; do prune+=(-o -path "./${d#./}"); done
mapfile -d '' files < <(find . \( "${prune[@]}" \) -prune -o \
  -type f \( -name '*.h' -o -name '*.hpp' -o -name '*.cpp' -o -name '*.cc' \) -print0 | sort -z)
if [[ ${#files[@]} -eq 0 ]]; then
  echo "format: no C++ files"
  exit 0
fi

if [[ ${1:-} == --check ]]; then
  bad=()
  for f in "${files[@]}"; do
    "$clang_format" --style=file --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
  done
  if [[ ${#bad[@]} -gt 0 ]]; then
    echo "format-check: ${#bad[@]} of ${#files[@]} C++ files are not clang-formatted (run 'make format'):"
    printf '  %s\n' "${bad[@]}"
    "$clang_format" --style=file --dry-run "${bad[@]}" 2>&1 | head -40
    exit 1
  fi
  echo "format-check: all ${#files[@]} C++ files are clang-formatted"
else
  "$clang_format" --style=file -i "${files[@]}"
  echo "format: formatted ${#files[@]} C++ files"
fi
