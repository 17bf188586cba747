#!/usr/bin/env bash
# The Turtlebot2 drivers end to end, without hardware, inside a private network namespace:
# activeslam_turtlebot_emulator plays the Kobuki and the RPLIDAR A2 on two pseudo-terminals
# (the robot simulated in two_static, its lidar raycast there), activeslam_kobuki and
# activeslam_rplidar talk to them over the serial protocols, activeslam_robot drives to the
# goal over udpm. On the way: garbage bytes, a wrong checksum and a truncated packet on both
# links (counted and dropped), the bumper pressed (EVENT, a stop), activeslam_robot frozen
# for 2.5 s (the base stops by itself 0.5 s after the last CMD_VEL), both devices
# unplugged for 1 s (the drivers reopen them, the robot carries on). Then SIGTERM: the
# drivers stop the base and the motor and exit 0.
# usage: turtlebot_test.sh BUILD_DIR
set -euo pipefail
source "$(dirname "$0")/../bus/netns.sh"
B=$1
tmp=$(mktemp -d); trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; for f in "$tmp"/*.out; do echo "== $f"; tail -n 25 "$f"; done; exit 1; }
now() { date +%s.%N; }

cat > "$tmp/robot.yaml" <<EOF2
lcm_url: "$URL"
start_pose: [0.8, 3.0, 0.0]   # two_static's start: the map frame is the world's
safety: {goal_tolerance_m: 0.2}
map: {dir: map}
EOF2

lcm-logger --lcm-url="$URL" -c EVENT -f -q "$tmp/event.lcmlog" &
logger=$!
"$B/activeslam_turtlebot_emulator" --world two_static --kobuki-link "$tmp/kobuki" --rplidar-link "$tmp/rplidar" \
  --max-s 50 --linger-s 3 --fault garbage@3 --fault checksum@3.5 --fault truncate@4 --fault bumper@5:0.4 \
  --fault unplug@11:1.0 > "$tmp/emulator.out" 2>&1 &
emu=$!
for _ in $(seq 50); do [ -L "$tmp/kobuki" ] && [ -L "$tmp/rplidar" ] && break; sleep 0.1; done
"$B/activeslam_kobuki" --device "$tmp/kobuki" --lcm-url "$URL" > "$tmp/kobuki.out" 2>&1 &
kob=$!
"$B/activeslam_rplidar" --device "$tmp/rplidar" --lcm-url "$URL" > "$tmp/rplidar.out" 2>&1 &
lid=$!
"$B/activeslam_robot" --config "$tmp/robot.yaml" --goal 5.2 3.0 --map-out "$tmp/map" --quiet > "$tmp/robot.out" 2>&1 &
robot=$!
sleep 6.5
frozen=$(now)
kill -STOP $robot
sleep 2.5
kill -CONT $robot
for _ in $(seq 500); do
  grep -q "emulator: goal reached\|emulator: collision\|emulator: no goal" "$tmp/emulator.out" && break
  sleep 0.1
done
grep -q "emulator: goal reached" "$tmp/emulator.out" || fail "the emulated robot did not reach its goal"
kill -TERM $robot $kob $lid
wait $robot || fail "activeslam_robot exited with $?"
wait $kob || fail "activeslam_kobuki exited with $? on SIGTERM"
wait $lid || fail "activeslam_rplidar exited with $? on SIGTERM"
set +e; wait $emu; emu_rc=$?; set -e
kill -INT $logger; wait $logger || true
[ $emu_rc -eq 0 ] || fail "the emulator exited with $emu_rc"
# The drivers' exit: the base's last command a stop, the lidar's motor off.
grep -q "the last speed 0 mm/s; .* motor pwm 0;" "$tmp/emulator.out" || fail "the base or the motor was left running"

# The frozen planner: the base was told to stop 0.5 s after the last CMD_VEL, by the driver
# itself; the bound leaves 1 s for a loaded machine's scheduling and is still well before
# the planner came back (2.5 s), which is when a driver without the timeout would stop.
stop=$(awk -v f="$frozen" '/emulator: base stopped at/ { if ($5 > f) { print $5; exit } }' "$tmp/emulator.out")
[ -n "$stop" ] || fail "the base was not stopped after activeslam_robot froze"
awk -v f="$frozen" -v s="$stop" 'BEGIN { d = s - f; printf "frozen planner: the base stopped %.3f s after the last CMD_VEL could have come\n", d; exit !(d < 1.5) }' \
  || fail "the stop came too late"
grep -q "activeslam_kobuki: CMD_VEL: none for 0.5 s, stopping" "$tmp/kobuki.out" || fail "no stale-command stop said"

# Faults: counted, dropped, reported; both devices reopened after the unplug.
grep -q "activeslam_kobuki: bumper central: stopping" "$tmp/kobuki.out" || fail "no bumper event"
grep -q "activeslam_kobuki: bumper cleared" "$tmp/kobuki.out" || fail "no bumper release"
[ "$(grep -c "activeslam_kobuki: $tmp/kobuki open" "$tmp/kobuki.out")" -ge 2 ] || fail "the Kobuki was not reopened"
[ "$(grep -c "activeslam_rplidar: $tmp/rplidar scanning" "$tmp/rplidar.out")" -ge 2 ] || fail "the RPLIDAR was not reopened"
k=$(grep "activeslam_kobuki: [0-9]* packets" "$tmp/kobuki.out")
r=$(grep "activeslam_rplidar: [0-9]* scans published" "$tmp/rplidar.out")
echo "$k"; echo "$r"
num() { echo "$1" | grep -o "[0-9]* $2" | head -1 | awk '{print $1}'; }
[ "$(num "$k" 'bad checksums')" -ge 1 ] && [ "$(num "$k" 'bytes skipped')" -ge 100 ] && \
  [ "$(num "$k" 'scans paired')" -ge 100 ] || fail "the Kobuki's counters (above) miss a fault"
echo "$k" | grep -q "base stopped" || fail "activeslam_kobuki did not stop the base at exit"
echo "$r" | grep -q "motor stopped" || fail "activeslam_rplidar did not stop the motor at exit"
[ "$(num "$r" 'bad nodes')" -ge 1 ] && [ "$(num "$r" 'scans published')" -ge 100 ] || fail "the RPLIDAR's counters (above) miss a fault"
# The bumper as EVENT on LCM (read from the log: sync word, event number, time, channel and
# data lengths, channel, data = type hash, utime, step, type, seed, world, detail).
python3 - "$tmp/event.lcmlog" <<'PY' || fail "the bumper's EVENT messages (above)"
import struct, sys
data = open(sys.argv[1], "rb").read()
seen, i = [], 0
while i + 28 <= len(data):
    sync, _, _, clen, dlen = struct.unpack(">IqqII", data[i:i + 28])
    assert sync == 0xEDA1DA01
    ch = data[i + 28:i + 28 + clen].decode()
    m = data[i + 28 + clen:i + 28 + clen + dlen]
    i += 28 + clen + dlen
    if ch != "EVENT":
        continue
    etype = m[8 + 12]
    wlen = struct.unpack(">i", m[8 + 21:8 + 25])[0]
    o = 8 + 25 + wlen
    dlen2 = struct.unpack(">i", m[o:o + 4])[0]
    seen.append((etype, m[o + 4:o + 4 + dlen2 - 1].decode()))
want = [(2, "bumper central"), (6, "bumper cleared")]
print("EVENT from the driver:", [s for s in seen if s[1].startswith("bumper")])
sys.exit(0 if all(w in seen for w in want) else 1)
PY
grep "emulator: goal reached\|emulator: base got" "$tmp/emulator.out"
grep "latency median" "$tmp/robot.out" || true
echo "OK"
