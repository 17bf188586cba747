#!/usr/bin/env bash
# Installs everything activeslam needs to build and test on Debian bookworm, as root.
# Idempotent: apt-get skips what is already installed; re-running is cheap.
set -euo pipefail

PKGS=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  libbox2d-dev libeigen3-dev libopencv-dev libmrpt-dev mrpt-common mrpt-apps
  liblcm-dev liblcm-bin
  libyaml-cpp-dev libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev libspdlog-dev nlohmann-json3-dev
  iproute2 util-linux xvfb xauth
  pybind11-dev python3-dev python3-venv
  # the interop module (docs/ros.md): MCAP and bag chunk codecs, CRCs, rosbag2 sqlite3
  zlib1g-dev libzstd-dev liblz4-dev libbz2-dev libsqlite3-dev
  # tools/fuzz.sh: libFuzzer and the sanitizer runtimes come with Debian's clang, not gcc
  clang-14 libclang-rt-14-dev libfuzzer-14-dev
)

missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "setup: all Debian packages present"
fi

# Python tools (training, tests of the Python binding): a virtual environment in .venv,
# on Debian's python3, which the binding is built for.
cd "$(dirname "$0")/.."
# A venv left without pip (its creation interrupted) is made again.
if [ ! -x .venv/bin/python ] || [ ! -x .venv/bin/pip ]; then
  echo "setup: creating .venv"
  /usr/bin/python3 -m venv --clear .venv
  rm -f .venv/.installed
fi
if [ ! -e .venv/.installed ] || [ tools/requirements.txt -nt .venv/.installed ]; then
  echo "setup: installing tools/requirements.txt into .venv"
  .venv/bin/pip install -q -r tools/requirements.txt
  touch .venv/.installed
fi
