#!/usr/bin/env bash
# The layering checks: for each OWN:UP:HEADER, the probe OWN (a header of the lower module's
# own) must build, so the harness works, and the probe UP (the upper module's HEADER) must
# not, failing because that header is not visible to the lower module.
# usage: probe.sh BUILD_DIR OWN:UP:HEADER...
set -uo pipefail
B=$1; shift
own=(); for p in "$@"; do own+=("${p%%:*}"); done
if ! out=$(cmake --build "$B" --target "${own[@]}" 2>&1); then
  echo "FAIL: a module's own header does not build:"; echo "$out"; exit 1
fi
fail=0
for p in "$@"; do
  IFS=: read -r o up header <<<"$p"
  if out=$(cmake --build "$B" --target "$up" 2>&1); then
    echo "FAIL: $up built: $header is visible where the layering forbids it"; fail=1
  elif ! grep -qF "$header: No such file or directory" <<<"$out"; then
    echo "FAIL: $up failed, but not for want of $header:"; echo "$out"; fail=1
  else
    echo "$o builds; $up fails: $header is not visible"
  fi
done
exit $fail
