#!/usr/bin/env bash
# Installs exactly the Debian packages Swiftlet's build and tests need. Idempotent: installs only
# what is missing; works as root or through sudo.
set -euo pipefail

# rt-tests: cyclictest, the OS's own release-lateness baseline for tools/overload-ramp.py.
PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev libboost-dev libspdlog-dev libfmt-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libsimbody-dev zlib1g-dev libzstd-dev liblz4-dev libnlopt-cxx-dev libsodium-dev
  nodejs python3 python3-matplotlib
  libgtest-dev libgmock-dev libbenchmark-dev
  libopencv-dev libapriltag-dev
  coinor-libipopt-dev
  rt-tests
)

# npm ships inside some nodejs builds (NodeSource); Debian's separate npm package conflicts with
# those, so it is only installed when no npm command exists.
missing=()
command -v npm >/dev/null 2>&1 || missing+=(npm)
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} Debian packages present"
else
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    SUDO="sudo"
  fi
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# npm packages used by tests (the official MCAP reader and its zstd/lz4 decompressors; node-mavlink,
# the independent MAVLink peer), into the
# project's own folder; again whenever one is missing or not at the version package.json pins.
here="$(cd "$(dirname "$0")" && pwd)"
npm_pinned_present() {
  node -e '
    const dir = require("path").resolve(process.argv[1]);
    for (const [name, version] of Object.entries(require(dir + "/package.json").dependencies)) {
      try {
        if (require(dir + "/node_modules/" + name + "/package.json").version !== version) process.exit(1);
      } catch { process.exit(1); }
    }' "$1" 2>/dev/null
}
for dir in mcap-check mavlink-peer; do
  if [ -f "$here/$dir/package-lock.json" ] && ! npm_pinned_present "$here/$dir"; then
    echo "install-deps: npm ci in tools/$dir"
    npm ci --prefix "$here/$dir" --no-audit --no-fund --loglevel=error
  fi
done
