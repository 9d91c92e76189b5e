#!/usr/bin/env bash
# Installs the Debian packages of debian-packages.txt that are not installed yet; does nothing
# (fast) when all are. Uses sudo unless run as root.
#   tools/install-deps.sh [PACKAGE_LIST]
set -euo pipefail

list=${1:-"$(dirname "$0")/../debian-packages.txt"}
mapfile -t wanted < <(sed -e 's/#.*//' "$list" | tr -s '[:space:]' '\n' | sed '/^$/d')
if [[ ${#wanted[@]} -eq 0 ]]; then
  echo "install-deps: no packages listed in $list" >&2
  exit 1
fi

declare -A installed=()
while IFS=$'\t' read -r name status; do
  [[ $status == installed ]] && installed[${name%%:*}]=1
done < <(dpkg-query -W -f='${Package}\t${db:Status-Status}\n' "${wanted[@]}" 2>/dev/null || true)

missing=()
for p in "${wanted[@]}"; do
  [[ -n ${installed[$p]:-} ]] || missing+=("$p")
done
if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#wanted[@]} Debian packages are installed"
  exit 0
fi

sudo=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo=(sudo)
fi
echo "install-deps: installing ${#missing[@]} Debian packages: ${missing[*]}"
"${sudo[@]}" apt-get update
"${sudo[@]}" env DEBIAN_FRONTEND=noninteractive \
  apt-get install -y --no-install-recommends "${missing[@]}"
