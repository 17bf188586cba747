#!/usr/bin/env bash
# activeslam_robot against scripted drivers (activeslam_robot_probe) over udpm inside a
# private network namespace, one fault at a time; each must end in a stop, or in the bad
# input dropped and counted, with the control loop running on and a complete map on disk:
#   slow_slam:   every SLAM update takes 500 ms: the emergency stop and the stale-input stop
#                still happen, and every control period still sends its command;
#   clock_jumps: SCAN/ODOM time an hour back, an hour ahead, right again: taken as clock
#                restarts (counted), commands finite, the loop running;
#   garbage:     1000 undecodable messages a second on SCAN and ODOM: dropped and counted;
#   scan_only:   SCAN without ODOM: zero velocity from the stale timeout on, and an EVENT.
# The latencies themselves are figures, measured by tools/robot_deadlines.sh, not asserted.
# usage: robot_faults_test.sh BUILD_DIR
set -euo pipefail
source "$(dirname "$0")/../bus/netns.sh"
source "$(dirname "$0")/robot_map_check.sh"
B=$1
tmp=$(mktemp -d); trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; for f in "$tmp"/*.out "$tmp"/*.json; do [ -e "$f" ] && { echo "== $f"; tail -n 20 "$f"; }; done; exit 1; }
cat > "$tmp/robot.yaml" <<EOF2
lcm_url: "$URL"
planner: {mode: goal_seeker}  # no map needed to drive: the faults, not the planner, are tested
map: {save_period_s: 1.0}
EOF2

# run NAME SCENARIO SLAM_DELAY_MS CHECK: the robot and the probe, then CHECK (python on the
# probe's json as j and the robot's deadline report as report) must hold.
run() {
  local name=$1 scenario=$2 delay=$3 check=$4
  "$B/activeslam_robot" --config "$tmp/robot.yaml" --map-out "$tmp/map_$name" --quiet \
    --test-slam-delay-ms "$delay" > "$tmp/$name.out" 2>&1 &
  local robot=$!
  sleep 0.5
  "$B/activeslam_robot_probe" --scenario "$scenario" --seconds 5 --out "$tmp/$name.json" \
    > "$tmp/${name}_probe.out" 2>&1 || fail "$name: the probe failed"
  kill -TERM $robot
  wait $robot || fail "$name: activeslam_robot exited with $? on SIGTERM"
  check_map "$tmp/map_$name"
  python3 - "$tmp/$name.json" "$tmp/$name.out" "$check" <<'PY' || fail "$name: $check"
import json, re, sys
j = json.load(open(sys.argv[1]))
report = open(sys.argv[2]).read()
def count(what):  # a figure of the deadline report, e.g. count("bad messages dropped")
    m = re.search(r"(\d+) " + re.escape(what), report)
    return int(m.group(1)) if m else -1
ok = eval(sys.argv[3])
print(("ok   " if ok else "FAIL ") + json.dumps(j, sort_keys=True))
sys.exit(0 if ok else 1)
PY
  echo "$name: $check"
}

run slow_slam timing 500 \
  'j["moving_before_obstacle"] and j["estop_event"] and j["estop_ms"] >= 0 and j["stale_event"] and j["stale_stop_s"] > 0 and j["commands"] >= 0.8 * j["expected_commands"] and count("scans skipped while busy") > 0'
run clock_jumps clock_jumps 0 \
  'j["moving_before"] and j["all_finite"] and j["commands"] >= 0.5 * j["expected_commands"] and count("clock restarts") >= 2'
run garbage garbage 0 \
  'j["moving_after"] and count("bad messages dropped") >= 0.9 * j["garbage_sent"] and j["commands"] >= 0.5 * j["expected_commands"]'
run scan_only scan_only 0 \
  'j["moving_before"] and j["stop_s"] > 0 and j["all_zero_after_stop"] and j["stale_event"]'
echo "OK"
