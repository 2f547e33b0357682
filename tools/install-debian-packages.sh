#!/usr/bin/env bash
# Installs the Debian packages listed in the file given as $1 that are not installed yet.
# Needs root (apt-get) only when something is missing.
set -euo pipefail
list=${1:?usage: install-debian-packages.sh PACKAGE_LIST}
missing=()
while read -r pkg; do
  [[ -z "$pkg" || "$pkg" == \#* ]] && continue
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done < "$list"
if (( ${#missing[@]} == 0 )); then
  echo "Debian packages: all present"
  exit 0
fi
echo "Debian packages to install: ${missing[*]}"
if [[ $(id -u) -ne 0 ]]; then
  echo "error: installing Debian packages needs root; run as root or: sudo apt-get install ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "Debian packages: installed ${#missing[@]}"
