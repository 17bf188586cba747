#!/usr/bin/env bash
# Sets up (tools/setup.sh) and builds activeslam in build/ (Release, Ninja).
# Safe to re-run: installs only what is missing and rebuilds only what changed.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)"
