#!/usr/bin/env bash
# activeslam_sim --realtime steps at wall-clock pace with the planner's latest command, and a
# planner that goes away leaves the robot standing (zero velocity after the command timeout).
# Inside a private network namespace.
# usage: realtime_test.sh BUILD_DIR
set -euo pipefail
source "$(dirname "$0")/netns.sh"
B=$1
tmp=$(mktemp -d); trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# 15 steps of 0.2 s: 3 s of wall-clock time.
timeout 20 "$B/activeslam_nav" --lcm-url "$URL" --exit-at-episode-end --max-s 15 > "$tmp/nav.out" 2>&1 &
nav=$!
start=$(date +%s.%N)
"$B/activeslam_sim" --world two_static --realtime --max-steps 15 --lcm-url "$URL" \
    --trajectory "$tmp/rt.tum" > "$tmp/sim.out" 2>&1
end=$(date +%s.%N)
wait $nav || true
cat "$tmp/sim.out" "$tmp/nav.out"
awk -v s="$start" -v e="$end" 'BEGIN { d = e - s; if (d < 2.9 || d > 6) { print "FAIL: 15 steps took " d " s"; exit 1 } print "15 steps in " d " s" }'
# The planner drove the robot: it came closer to the goal (two_static: start (0.8, 3.0), goal
# (5.2, 3.0), 4.4 m apart). Which way round the obstacles it goes is the policy's choice, so
# the check is the distance to the goal, not x.
read -r x y < <(tail -n 1 "$tmp/rt.tum" | awk '{print $2, $3}')
awk -v x="$x" -v y="$y" 'BEGIN { d = sqrt((5.2 - x)^2 + (3.0 - y)^2);
  if (d > 4.0) { print "FAIL: robot at (" x ", " y "), " d " m from the goal: it did not follow the commands"; exit 1 } }'

# No planner at all: the robot must stand still.
"$B/activeslam_sim" --world two_static --realtime --max-steps 6 --lcm-url "$URL" \
    --trajectory "$tmp/alone.tum" > "$tmp/alone.out" 2>&1
x0=$(head -n 1 "$tmp/alone.tum" | awk '{print $2}'); x1=$(tail -n 1 "$tmp/alone.tum" | awk '{print $2}')
[ "$x0" = "$x1" ] || fail "without a planner the robot moved from $x0 to $x1"
grep -q "6 without an answer" "$tmp/alone.out" || fail "unanswered steps not reported"
echo "OK"
