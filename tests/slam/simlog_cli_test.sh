#!/usr/bin/env bash
# activeslam_simlog end to end: a short simulated rawlog that activeslam_rawlog reads back with
# its ground truth and MRPT's own reader (rawlog-edit, mrpt-apps) accepts; bad routes and bad
# ground-truth files are clear errors naming the file.
# usage: simlog_cli_test.sh BUILD_DIR
set -uo pipefail
B=$1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
F=$tmp/short.rawlog

"$B/activeslam_simlog" --world four_static --route "[[3.0, 0.8]]" --seed 2 --rawlog "$F" \
    > "$tmp/simlog.txt" 2>&1 || fail "simlog: $(cat "$tmp/simlog.txt")"
cat "$tmp/simlog.txt"
n=$(wc -l < "$F.GT.txt")
[ "$n" -ge 25 ] && [ "$n" -le 40 ] || fail "expected about 30 ground-truth poses, got $n"
read -r t0 x y yaw < "$F.GT.txt"
[ "$x $y $yaw" = "0.000000 0.000000 0.000000" ] || fail "ground truth does not start at the origin: $x $y $yaw"
grep -q "^$n scans\|, $n scans" "$tmp/simlog.txt" || fail "summary does not say $n scans"

"$B/activeslam_rawlog" --rawlog "$F" --gt "$F.GT.txt" --out "$tmp/run" > "$tmp/run.txt" 2>&1 ||
  fail "rawlog: $(cat "$tmp/run.txt")"
cat "$tmp/run.txt"
grep -q "$n scans" "$tmp/run.txt" || fail "activeslam_rawlog did not read $n scans"
[ "$(wc -l < "$tmp/run/trajectory_slam.tum")" -eq "$n" ] || fail "not one pose per scan"
ate=$(tr -d '\n ' < "$tmp/run/metrics.json" | grep -o '"ate_rmse_m":[^,}]*' | cut -d: -f2)
[ -n "$ate" ] || fail "no ate_rmse_m in metrics.json"
awk -v a="$ate" 'BEGIN { exit !(a < 0.1) }' || fail "ATE $ate m on a 2 m drive"

if command -v rawlog-edit > /dev/null; then
  rawlog-edit --info -i "$F" > "$tmp/info.txt" 2>&1 || fail "rawlog-edit --info: $(cat "$tmp/info.txt")"
  grep -q "Actions/SensoryFrame format *: Yes" "$tmp/info.txt" || fail "rawlog-edit: $(cat "$tmp/info.txt")"
  grep -q "LIDAR */ *$n /5.000" "$tmp/info.txt" || fail "rawlog-edit does not see $n scans at 5 Hz: $(cat "$tmp/info.txt")"
  echo "rawlog-edit reads $n scans"
else
  echo "SKIPPED: rawlog-edit is missing (apt-get install mrpt-apps): MRPT's own reader not checked"
fi

# Bad ground truth: missing, a line of five columns.
"$B/activeslam_rawlog" --rawlog "$F" --gt "$tmp/none.GT.txt" --out "$tmp/x" > "$tmp/e1.txt" 2>&1; rc=$?
[ $rc -eq 2 ] && grep -q "$tmp/none.GT.txt" "$tmp/e1.txt" || fail "missing ground truth: exit $rc, $(cat "$tmp/e1.txt")"
{ head -n 3 "$F.GT.txt"; echo "1577836801.0 0 0 0 9"; } > "$tmp/five.GT.txt"
"$B/activeslam_rawlog" --rawlog "$F" --gt "$tmp/five.GT.txt" --out "$tmp/x" > "$tmp/e2.txt" 2>&1; rc=$?
[ $rc -eq 2 ] && grep -q "$tmp/five.GT.txt:4" "$tmp/e2.txt" || fail "five columns: exit $rc, $(cat "$tmp/e2.txt")"

# Bad routes: a typo in a route file, a wall on the way.
printf 'waypoints: [[3.0, 0.8]]\nspeed: 0.3\n' > "$tmp/typo.yaml"
"$B/activeslam_simlog" --world four_static --route "$tmp/typo.yaml" --rawlog "$tmp/t.rawlog" > "$tmp/e3.txt" 2>&1; rc=$?
[ $rc -eq 2 ] && grep -q "$tmp/typo.yaml:2: speed: unknown key" "$tmp/e3.txt" || fail "route typo: exit $rc, $(cat "$tmp/e3.txt")"
"$B/activeslam_simlog" --world four_static --route "[[3.0, 0.8], [3.0, -2.0]]" --rawlog "$tmp/w.rawlog" > "$tmp/e4.txt" 2>&1; rc=$?
[ $rc -eq 1 ] && grep -q "waypoints\[1\] (3, -2): the robot hits" "$tmp/e4.txt" || fail "wall: exit $rc, $(cat "$tmp/e4.txt")"
echo OK
