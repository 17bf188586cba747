#!/usr/bin/env bash
# Sets up (tools/setup.sh) and builds activeslam in build/ (Release, Ninja).
# --sanitize: builds instead in build-asan/ with AddressSanitizer and UBSan (ACTIVESLAM_SANITIZE),
# without the benchmark and the Python binding, which the sanitized tests do not run.
# Safe to re-run: installs only what is missing and rebuilds only what changed.
set -euo pipefail
cd "$(dirname "$0")/.."
case "${1:-}" in
  "") ;;
  --sanitize) sanitize=1 ;;
  *) echo "usage: bash tools/build.sh [--sanitize]" >&2; exit 2 ;;
esac
bash tools/setup.sh
if [ -n "${sanitize:-}" ]; then
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DACTIVESLAM_SANITIZE=ON \
    -DACTIVESLAM_BUILD_BENCH=OFF -DACTIVESLAM_BUILD_PYTHON=OFF
  cmake --build build-asan -j "$(nproc)"
else
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
  cmake --build build -j "$(nproc)"
fi
