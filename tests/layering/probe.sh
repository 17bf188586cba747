#!/usr/bin/env bash
# One layering check: the probe including a header of the lower module's own must build (so
# the harness works), and the probe including the upper module's header must not, failing
# because that header is not visible to the lower module.
# usage: probe.sh BUILD_DIR OWN_TARGET UP_TARGET UP_HEADER
set -uo pipefail
B=$1 own=$2 up=$3 header=$4
if ! out=$(cmake --build "$B" --target "$own" 2>&1); then
  echo "FAIL: $own (a module's own header) does not build:"; echo "$out"; exit 1
fi
if out=$(cmake --build "$B" --target "$up" 2>&1); then
  echo "FAIL: $up built: $header is visible where the layering forbids it"; exit 1
fi
if ! grep -qF "$header: No such file or directory" <<<"$out"; then
  echo "FAIL: $up failed, but not for want of $header:"; echo "$out"; exit 1
fi
echo "$own builds; $up fails: $header is not visible"
