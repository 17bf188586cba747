#!/usr/bin/env bash
# activeslam_run --view under Xvfb: the live window opens, draws every step, and its last
# frame (--view-snapshot) is a PNG; without a display, or with one nobody serves, it refuses
# with a clear message.
# usage: view_test.sh ACTIVESLAM_RUN
set -euo pipefail
run=$1
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
xvfb-run -a "$run" --world dynamic --mode hybrid --max-steps 20 --view \
  --view-snapshot "$out/view.png" --quiet --no-log --out "$out/run" 2>"$out/err" || { cat "$out/err"; exit 1; }
[ "$(head -c 8 "$out/view.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || { echo "FAIL: no PNG snapshot"; exit 1; }
[ -s "$out/run/metrics.json" ] || { echo "FAIL: the run left no metrics"; exit 1; }
set +e
msg=$(env -u DISPLAY "$run" --world four_static --view --quiet --out "$out/none" 2>&1); rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "needs a display" <<<"$msg" || { echo "FAIL: without a display: exit $rc: $msg"; exit 1; }
[ ! -e "$out/none" ] || { echo "FAIL: it started a run without a display"; exit 1; }
# A display nobody serves: the probe (a process of its own) fails, and the run does not start.
set +e
msg2=$(DISPLAY=:97 "$run" --world four_static --view --quiet --out "$out/unserved" 2>&1); rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "cannot open a window on DISPLAY=:97" <<<"$msg2" || { echo "FAIL: unserved display: exit $rc: $msg2"; exit 1; }
[ ! -e "$out/unserved" ] || { echo "FAIL: it started a run on an unserved display"; exit 1; }
echo "OK: the live view drew under Xvfb; without a display: $msg"
