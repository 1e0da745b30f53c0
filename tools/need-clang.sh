#!/usr/bin/env bash
# Installs Debian's clang and its sanitiser runtimes (for the fuzzing and sanitiser
# builds; the runtimes are only a recommendation of clang's) when clang is missing.
set -euo pipefail
command -v clang++ >/dev/null &&
  dpkg-query -W -f='${Status}' libclang-rt-14-dev 2>/dev/null | grep -q "install ok installed" &&
  exit 0
if [ "$(id -u)" -ne 0 ]; then
  echo "$(basename "$0"): needs clang (Debian's 'clang'); run as root to install it" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get -o DPkg::Lock::Timeout=300 install -y -q --no-install-recommends clang libclang-rt-14-dev ||
  { apt-get -o DPkg::Lock::Timeout=300 update -q &&
    apt-get -o DPkg::Lock::Timeout=300 install -y -q --no-install-recommends clang libclang-rt-14-dev; }
