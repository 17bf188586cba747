#!/usr/bin/env bash
# activeslam_robot against activeslam_sim --realtime standing in for the robot's drivers, in
# separate processes over udpm inside a private network namespace (no packet leaves it):
#   1. it drives four_static to the goal, garbage on its input channels dropped and counted;
#   2. the simulator killed mid-run: only zero velocity once the stale timeout has passed,
#      and the map saved so far stays on disk; the simulator restarted: it drives again;
#   3. SIGTERM: a valid map on disk, a clean exit, and zero velocity as the last CMD_VEL.
# Every CMD_VEL is recorded from outside by the standard lcm-logger.
# usage: robot_test.sh BUILD_DIR
set -euo pipefail
source "$(dirname "$0")/../bus/netns.sh"
B=$1
tmp=$(mktemp -d); trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; for f in "$tmp"/*.out; do echo "== $f"; tail -n 20 "$f"; done; exit 1; }
now() { date +%s.%N; }
cat > "$tmp/robot.yaml" <<EOF
lcm_url: "$URL"
stale_timeout_s: 0.5
map: {dir: map, save_period_s: 1.0}
channels: {pose: ROBOT_POSE}  # the planner steers on what SLAM publishes there
EOF
source "$(dirname "$0")/robot_map_check.sh"

# An LCM log of garbage on the robot's inputs: truncated, bit-flipped and foreign bytes on
# SCAN, ODOM and GOAL (LCM's log format: sync word, event number, time, lengths, channel, data).
python3 - "$tmp/garbage.lcmlog" <<'PY'
import random, struct, sys
rng = random.Random(7)
with open(sys.argv[1], "wb") as f:
    for k in range(60):
        ch = [b"SCAN", b"ODOM", b"GOAL"][k % 3]
        data = bytes(rng.randrange(256) for _ in range(rng.choice([0, 3, 8, 40, 900])))
        f.write(struct.pack(">IqqII", 0xEDA1DA01, k, 1_000_000 + 50_000 * k, len(ch), len(data)) + ch + data)
PY

# 1. To the goal, the robot binary started first (it waits for its drivers), with garbage
#    played onto its inputs while it drives.
"$B/activeslam_robot" --config "$tmp/robot.yaml" --map-out "$tmp/map1" --quiet > "$tmp/robot1.out" 2>&1 &
robot=$!
sleep 0.5
timeout 120 "$B/activeslam_sim" --world four_static --realtime --lcm-url "$URL" > "$tmp/sim1.out" 2>&1 &
sim=$!
sleep 3
lcm-logplayer --lcm-url="$URL" "$tmp/garbage.lcmlog"
wait $sim || fail "the simulator failed"
grep -q "four_static seed 1: goal after" "$tmp/sim1.out" || fail "no goal: $(cat "$tmp/sim1.out")"
kill -TERM $robot
wait $robot || fail "activeslam_robot exited with $? on SIGTERM"
check_map "$tmp/map1"
grep -q "latency median" "$tmp/robot1.out" || fail "no latency report"
dropped=$(grep -o '[0-9]* bad messages dropped' "$tmp/robot1.out" | awk '{print $1}')
[ "${dropped:-0}" -ge 20 ] || fail "only ${dropped:-0} of the garbage messages counted as dropped"
echo "1. to the goal over udpm: $(grep -o 'goal after [0-9]* steps' "$tmp/sim1.out"), $dropped garbage messages dropped and counted"

# 2. and 3.
lcm-logger --lcm-url="$URL&recv_buf_size=4194304" -c CMD_VEL -f -q "$tmp/cmd.lcmlog" &
logger=$!
"$B/activeslam_robot" --config "$tmp/robot.yaml" --map-out "$tmp/map2" > "$tmp/robot2.out" 2>&1 &
robot=$!
sleep 0.5
"$B/activeslam_sim" --world four_static --realtime --lcm-url "$URL" > "$tmp/sim2.out" 2>&1 &
sim=$!
sleep 6
kill -KILL $sim; wait $sim 2>/dev/null || true
killed=$(now)
sleep 2.5
check_map "$tmp/map2" --running  # saved while it ran: the kill lost at most one save period
restarted=$(now)
seen=$(grep -c "SCAN: receiving again" "$tmp/robot2.out" || true)
"$B/activeslam_sim" --world four_static --realtime --lcm-url "$URL" --max-steps 60 > "$tmp/sim3.out" 2>&1 &
sim=$!
for _ in $(seq 50); do  # the new driver's first scans, however long it takes to start
  [ "$(grep -c "SCAN: receiving again" "$tmp/robot2.out" || true)" -gt "$seen" ] && break
  sleep 0.1
done
resumed=$(now)
sleep 3
kill -TERM $robot
wait $robot || fail "activeslam_robot exited with $? on SIGTERM"
wait $sim || true
sleep 0.3
kill -INT $logger; wait $logger || true
check_map "$tmp/map2"
grep -q "SCAN: no message" "$tmp/robot2.out" || fail "the stale input was not reported"

"$B/activeslam_replay" --log "$tmp/cmd.lcmlog" --print-commands > "$tmp/cmd.txt"
awk -v k="$killed" -v r="$restarted" -v u="$resumed" '
  { t = $2; moving = ($4 != 0 || $5 != 0) }
  t < k && moving { before++ }
  t > k + 0.5 + 0.3 && t < r { after++; if (moving) bad++ }
  t > u && moving { again++ }
  { last = moving }
  END {
    if (before < 5) { print "FAIL: only " before+0 " moving commands before the kill"; exit 1 }
    if (after < 5 || bad > 0) { print "FAIL: " bad+0 " of " after+0 " commands after the timeout still move"; exit 1 }
    if (again < 5) { print "FAIL: only " again+0 " moving commands in the 3 s after the restart"; exit 1 }
    if (last) { print "FAIL: the last CMD_VEL is not zero"; exit 1 }
    print "2. killed: " after " commands, all zero, once the timeout passed; restarted: " again " moving commands"
    print "3. SIGTERM: the last CMD_VEL is zero"
  }' "$tmp/cmd.txt" || fail "the recorded commands (above)"
grep "latency median" "$tmp/robot2.out"
echo "OK"
