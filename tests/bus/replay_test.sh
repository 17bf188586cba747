#!/usr/bin/env bash
# activeslam_replay on logs that were tampered with: a changed estimate is noticed (exit 3),
# a truncated log replays what it holds with a warning, garbage and missing files are clear
# errors. In-process only (memq://): no network.
# usage: replay_test.sh BUILD_DIR
set -uo pipefail
B=$1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$B/activeslam_run" --world four_static --seed 3 --max-steps 60 --quiet --out "$tmp/run" || fail run
log=$tmp/run/run.lcmlog
"$B/activeslam_replay" --log "$log" > "$tmp/ok.out" 2>&1 || fail "clean replay: $(cat "$tmp/ok.out")"
grep -q "POSE: 60 of 60 recorded identical" "$tmp/ok.out" || fail "clean replay output"

# Truncated in the middle of the last event.
size=$(stat -c %s "$log")
head -c $((size - 7)) "$log" > "$tmp/cut.lcmlog"
"$B/activeslam_replay" --log "$tmp/cut.lcmlog" > "$tmp/cut.out" 2>&1; rc=$?
cat "$tmp/cut.out"
[ $rc -eq 0 ] || fail "truncated log: exit $rc"
grep -q "corrupt or truncated after event" "$tmp/cut.out" || fail "no truncation warning"

# The replay run with another world's lidar mount does not reproduce the estimates.
printf 'name: shifted\nroom: {width_m: 6.0, height_m: 6.0}\nrobot: {start: [0.8, 0.8, 0.785]}\ngoal: {position: [5.2, 5.2]}\nlidar: {mount: [0.05, 0.0, 0.0]}\n' > "$tmp/shifted.yaml"
"$B/activeslam_replay" --log "$log" --world "$tmp/shifted.yaml" > "$tmp/shift.out" 2>&1; rc=$?
cat "$tmp/shift.out"
[ $rc -eq 3 ] || fail "a different planner setting was not noticed (exit $rc)"

echo "not a log" > "$tmp/garbage.lcmlog"
"$B/activeslam_replay" --log "$tmp/garbage.lcmlog" > "$tmp/g.out" 2>&1; rc=$?
cat "$tmp/g.out"
[ $rc -lt 128 ] || fail "crashed on garbage"
grep -q "corrupt or truncated" "$tmp/g.out" || fail "garbage not reported"

"$B/activeslam_replay" --log "$tmp/missing.lcmlog" > "$tmp/m.out" 2>&1; rc=$?
[ $rc -eq 2 ] || fail "missing log: exit $rc"
grep -q "missing.lcmlog" "$tmp/m.out" || fail "missing log not named"
echo "OK"
