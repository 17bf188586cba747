#!/usr/bin/env bash
# activeslam_run end to end on a paper world: it must reach the goal, and every output file
# must exist and parse. EXPECT is "goal" where the evaluation puts the mode at >= 95% in that
# world, "any" (goal, collision or timeout) elsewhere.
# usage: run_outputs_test.sh ACTIVESLAM_RUN WORLD MODE SEED EXPECT
set -euo pipefail
run=$1; world=$2; mode=$3; seed=$4; expect=$5
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
"$run" --world "$world" --mode "$mode" --seed "$seed" --quiet --out "$out"
for f in metrics.json map.pgm map.yaml map.png trajectory.png actions.png trajectory_gt.tum \
         trajectory_slam.tum trajectory_odom.tum run.lcmlog; do
  [ -s "$out/$f" ] || { echo "FAIL: $f missing or empty"; exit 1; }
done
for f in map.png trajectory.png actions.png; do
  [ "$(head -c 8 "$out/$f" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || { echo "FAIL: $f is not a PNG"; exit 1; }
done
head -c 2 "$out/map.pgm" | grep -q P5 || { echo "FAIL: map.pgm is not a binary PGM"; exit 1; }
/usr/bin/python3 - "$out" "$world" "$mode" "$seed" "$expect" <<'PY'
import json, sys
out, world, mode, seed, expect = sys.argv[1:]
m = json.load(open(out + "/metrics.json"))
need = ["world", "seed", "mode", "outcome", "steps", "sim_time_s", "wall_time_s", "real_time_factor",
        "path_length_m", "min_clearance_m", "ate_rmse_m", "final_pose_error_m", "map_precision",
        "map_recall", "map_coverage", "slam_update_ms_median", "policy_forward_us_median"]
missing = [k for k in need if k not in m]
assert not missing, f"metrics.json lacks {missing}"
assert m["world"] == world and m["mode"] == mode and m["seed"] == int(seed), m
if expect == "goal":
    assert m["outcome"] == "goal", f"outcome {m['outcome']} ({m.get('collided_with')})"
else:
    assert m["outcome"] in ("goal", "collision", "timeout"), m["outcome"]
assert m["ate_rmse_m"] < 0.1 and m["map_precision"] > 0.9, m
if mode in ("d3qn", "hybrid") and m["steps"] > 5:
    assert m["policy_forward_us_median"] > 0 or mode == "hybrid", m
for name in ("gt", "slam", "odom"):
    rows = [l.split() for l in open(f"{out}/trajectory_{name}.tum")]
    assert len(rows) >= 10 and all(len(r) == 8 for r in rows), name
    [float(v) for r in rows for v in r]
y = open(out + "/map.yaml").read()
assert "image: map.pgm" in y and "resolution:" in y, y
print("OK", world, mode, m["outcome"], m["steps"], "steps")
PY
