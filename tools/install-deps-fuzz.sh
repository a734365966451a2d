#!/usr/bin/env bash
# The Debian packages `make fuzz` needs on top of tools/install-deps.sh: clang and its runtime
# libraries (libFuzzer, ASan, UBSan). Kept out of the default dependencies so that builds and CI
# that do not fuzz do not install a second compiler. Idempotent; works as root or through sudo.
set -euo pipefail

PACKAGES=(clang libclang-rt-dev)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps-fuzz: all ${#PACKAGES[@]} Debian packages present"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps-fuzz: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  SUDO="sudo"
fi
echo "install-deps-fuzz: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
