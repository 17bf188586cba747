#!/usr/bin/env bash
# activeslam_run --realtime paces the loop at wall-clock speed: 15 steps of 0.2 s take about
# 3 s, where the default runs them in a small fraction of that.
# usage: realtime_run_test.sh ACTIVESLAM_RUN
set -euo pipefail
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
"$1" --world four_static --realtime --max-steps 15 --quiet --no-log --out "$out/rt"
"$1" --world four_static --max-steps 15 --quiet --no-log --out "$out/fast"
/usr/bin/python3 - "$out" <<'PY'
import json, sys
rt = json.load(open(sys.argv[1] + "/rt/metrics.json"))
fast = json.load(open(sys.argv[1] + "/fast/metrics.json"))
assert rt["steps"] == 15 and fast["steps"] == 15
# Pacing sleeps to each step's start: 14 sleeps of 0.2 s at least; not much more.
assert 0.8 < rt["real_time_factor"] < 1.2, rt["real_time_factor"]
assert fast["real_time_factor"] > 3, fast["real_time_factor"]
print("OK: real-time factor", round(rt["real_time_factor"], 2), "paced,",
      round(fast["real_time_factor"], 1), "flat out")
PY
