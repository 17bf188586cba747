#!/usr/bin/env bash
# Explore mode end to end on a small two-room world without a goal: activeslam_run maps it
# by itself to full coverage and writes its outputs; the goal modes refuse the goal-less
# world with a clear message (exit 2), in activeslam_run and activeslam_eval alike.
# usage: explore_test.sh ACTIVESLAM_RUN ACTIVESLAM_EVAL WORLD [STRATEGY]
set -euo pipefail
run=$1; eval_=$2; world=$3; strategy=${4:-information}
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT

for tool in "$run" "$eval_"; do
  set +e
  msg=$("$tool" --world "$world" --mode classical 2>&1 >/dev/null); rc=$?
  set -e
  [ "$rc" -eq 2 ] || { echo "FAIL: $(basename "$tool") --mode classical on a world without a goal: exit $rc"; exit 1; }
  grep -q "goal: missing, and --mode classical drives to it (--mode explore needs none)" <<<"$msg" \
    || { echo "FAIL: $(basename "$tool"): unclear refusal: $msg"; exit 1; }
done
"$run" --world "$world" --mode explore --validate --quiet || { echo "FAIL: --mode explore --validate refused"; exit 1; }

"$run" --world "$world" --mode explore --explore-strategy "$strategy" --seed 1 --quiet --no-log --out "$out"
for f in metrics.json coverage.png trajectory.png map.pgm map.yaml trajectory_gt.tum trajectory_slam.tum; do
  [ -s "$out/$f" ] || { echo "FAIL: $f missing or empty"; exit 1; }
done
[ "$(head -c 8 "$out/coverage.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || { echo "FAIL: coverage.png is not a PNG"; exit 1; }
/usr/bin/python3 - "$out" "$strategy" <<'PY'
import json, sys
out, strategy = sys.argv[1:]
m = json.load(open(out + "/metrics.json"))
for k in ["coverage", "explored_m2", "time_to_90_coverage_s", "path_length_m", "ate_rmse_m",
          "map_precision", "map_recall", "coverage_over_time", "explore_strategy"]:
    assert k in m, f"metrics.json lacks {k}"
assert m["mode"] == "explore" and m["explore_strategy"] == strategy, m
assert m["outcome"] == "explored", f"outcome {m['outcome']} ({m.get('collided_with')}) at coverage {m['coverage']:.3f}"
assert m["coverage"] >= 0.98, f"coverage {m['coverage']:.3f}"
assert m["time_to_90_coverage_s"] is not None and 0 < m["time_to_90_coverage_s"] <= m["sim_time_s"], m
assert abs(m["explored_m2"] - m["coverage"] * m["reachable_m2"]) < 1e-6, m
assert m["map_precision"] >= 0.95 and m["ate_rmse_m"] <= 0.1, (m["map_precision"], m["ate_rmse_m"])
s = m["coverage_over_time"]
assert len(s) >= 3 and all(b["t_s"] >= a["t_s"] for a, b in zip(s, s[1:])), s[:3]
print(f"OK explore/{strategy}: coverage {m['coverage']:.3f} in {m['sim_time_s']:.1f} s, path {m['path_length_m']:.2f} m, "
      f"ATE {m['ate_rmse_m']:.3f} m, precision {m['map_precision']:.3f}")
PY
