#!/usr/bin/env bash
# Installs every Debian package the build, the tests and the tools need. Idempotent and
# non-interactive: runs apt-get only when something is missing.
set -euo pipefail

packages=(
  # build
  build-essential cmake ninja-build pkg-config
  # libraries
  libeigen3-dev libceres-dev libspdlog-dev libfmt-dev libpcap-dev libyaml-cpp-dev
  libnanoflann-dev libtinyxml2-dev libcli11-dev nlohmann-json3-dev libsystemd-dev
  libcairo2-dev libembree-dev zlib1g-dev libjemalloc-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # tools the tests run: numpy for the evaluator's reference, an independent DBC decoder,
  # CAN utilities, the QEMU CAN harness, unit checks, packet tools
  python3 python3-numpy python3-canmatrix python3-can can-utils qemu-system-x86 busybox-static kmod cpio xz-utils
  systemd iproute2 tshark
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$package")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

sudo=()
if [ "$(id -u)" -ne 0 ]; then
  sudo=(sudo)
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
