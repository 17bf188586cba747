#!/usr/bin/env bash
# The robot's deadlines with SLAM slowed on purpose: activeslam_robot against scripted drivers
# (activeslam_robot_probe) over udpm in a private network namespace (root), the robot pinned
# to CPU 0 and the probe to CPU 1. For each setting it measures, from the drivers' side, the
# CMD_VEL period jitter (|period - 200 ms|, median and p99 over the measured phase), the time
# from the first scan showing an obstacle inside the stop distance to the stop, and the time
# from the last SCAN/ODOM to zero velocity; the robot's own deadline report is kept beside.
# The default stale_timeout_s (0.4 s). A benchmark, not a test: about 2 minutes.
#   bash tools/robot_deadlines.sh [--seconds N (30)] [--out FILE (results/robot_deadlines.json)]
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
source tools/stamp.sh
export STAMP_COMMIT=$commit STAMP_MACHINE=$machine
source tests/bus/netns.sh
B=${ACTIVESLAM_BUILD_DIR:-build}
SECONDS_MEASURED=30
OUT=results/robot_deadlines.json
while [ $# -gt 0 ]; do
  case $1 in
    --seconds) SECONDS_MEASURED=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    *) echo "robot_deadlines.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
for exe in activeslam_robot activeslam_robot_probe; do
  [ -x "$B/$exe" ] || { echo "robot_deadlines.sh: $B/$exe is missing; build first: bash tools/build.sh" >&2; exit 2; }
done
# The instrument runs at a real-time priority where it may, so that its own scheduling does
# not show as the robot's jitter; the robot runs as it would, at the normal priority.
PROBE_PRIO="chrt -f 10"
$PROBE_PRIO true 2>/dev/null || PROBE_PRIO=""
tmp=$(mktemp -d); trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$tmp"' EXIT

# measure NAME SLAM_DELAY_MS STALE_TIMEOUT_S
measure() {
  local name=$1 delay=$2 stale=$3
  cat > "$tmp/$name.yaml" <<EOF2
lcm_url: "$URL"
stale_timeout_s: $stale
planner: {mode: goal_seeker}  # drives without a map, so every phase starts from motion
EOF2
  taskset -c 0 "$B/activeslam_robot" --config "$tmp/$name.yaml" --map-out "$tmp/map_$name" --quiet \
    --test-slam-delay-ms "$delay" > "$tmp/$name.out" 2>&1 &
  local robot=$!
  sleep 0.5
  $PROBE_PRIO taskset -c 1 "$B/activeslam_robot_probe" --scenario timing --seconds "$SECONDS_MEASURED" --out "$tmp/$name.json"
  kill -TERM $robot
  wait $robot
  echo "robot_deadlines.sh: $name done"
}
measure slam_real 0 0.4
measure slam_500ms 500 0.4

python3 - "$tmp" "$ROOT/$OUT" <<'PY'
import json, os, re, sys
tmp, out = sys.argv[1], sys.argv[2]
runs = []
for name, delay, stale in (("slam_real", 0, 0.4), ("slam_500ms", 500, 0.4)):
    j = json.load(open(os.path.join(tmp, name + ".json")))
    report = [l for l in open(os.path.join(tmp, name + ".out")) if "safety loop:" in l]
    runs.append({"name": name, "slam_delay_ms": delay, "stale_timeout_s": stale, "control_rate_hz": 5.0,
                 "probe": j, "robot_report": report[-1].strip() if report else ""})
doc = {"commit": os.environ["STAMP_COMMIT"], "machine": os.environ["STAMP_MACHINE"],
       "command": "bash tools/robot_deadlines.sh", "runs": runs}
os.makedirs(os.path.dirname(out), exist_ok=True)
with open(out, "w") as f:
    json.dump(doc, f, indent=2)
    f.write("\n")
for r in runs:
    p = r["probe"]
    print(f"{r['name']}: period jitter p99 {p['period_jitter_ms']['p99']:.2f} ms, e-stop {p['estop_ms']:.1f} ms, "
          f"stale stop {p['stale_stop_s']:.3f} s (timeout {r['stale_timeout_s']} s)")
print("robot_deadlines.sh: wrote", out)
PY
