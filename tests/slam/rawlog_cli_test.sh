#!/usr/bin/env bash
# activeslam_rawlog on MRPT's real-robot dataset (Debian's mrpt-common): the run completes,
# writes its map and trajectories, and ends near MRPT's own reference (its regression test
# expects x = 3.4548 m, y = -18.0399 m, yaw = -86.48 deg). Bad files are clear errors.
# usage: rawlog_cli_test.sh BUILD_DIR
set -uo pipefail
B=$1
D=/usr/share/mrpt/datasets
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$B/activeslam_rawlog" --rawlog "$D/2006-01ENE-21-SENA_Telecom Faculty_one_loop_only.rawlog" \
    --out "$tmp/telecom" > "$tmp/out.txt" 2>&1 || fail "run: $(cat "$tmp/out.txt")"
cat "$tmp/out.txt"
for f in map.pgm map.yaml map.png trajectory_slam.tum trajectory_odom.tum metrics.json; do
  [ -s "$tmp/telecom/$f" ] || fail "missing $f"
done
[ "$(wc -l < "$tmp/telecom/trajectory_slam.tum")" -eq 225 ] || fail "not one pose per scan"
# Final pose within 1.5 m and 5 degrees of MRPT's reference; odometry alone is 9 m off.
read -r x y yaw < <(tr -d '\n ' < "$tmp/telecom/metrics.json" |
  sed -E 's/.*"final_pose":\{"x_m":([^,]*),"y_m":([^,]*),"yaw_deg":([^}]*)\}.*/\1 \2 \3/')
awk -v x="$x" -v y="$y" -v yaw="$yaw" 'BEGIN {
  d = sqrt((x - 3.4548)^2 + (y + 18.0399)^2); a = yaw + 86.48; if (a < 0) a = -a
  printf "final pose %.3f %.3f %.2f deg: %.2f m and %.2f deg from MRPT'"'"'s reference\n", x, y, yaw, d, a
  if (d > 1.5 || a > 5) exit 1 }' || fail "final pose too far from the reference"

echo "not a rawlog" > "$tmp/bad.rawlog"
"$B/activeslam_rawlog" --rawlog "$tmp/bad.rawlog" --out "$tmp/bad" > "$tmp/bad.txt" 2>&1; rc=$?
[ $rc -eq 2 ] || fail "foreign file: exit $rc"
grep -q "bad.rawlog: not a rawlog" "$tmp/bad.txt" || fail "foreign file: $(cat "$tmp/bad.txt")"
head -c 80000 "$D/2006-01ENE-21-SENA_Telecom Faculty_one_loop_only.rawlog" > "$tmp/cut.rawlog"
"$B/activeslam_rawlog" --rawlog "$tmp/cut.rawlog" --out "$tmp/cut" > "$tmp/cut.txt" 2>&1; rc=$?
[ $rc -eq 2 ] || fail "truncated file: exit $rc"
grep -q "truncated or corrupt" "$tmp/cut.txt" || fail "truncated file: $(cat "$tmp/cut.txt")"
"$B/activeslam_rawlog" --rawlog "$tmp/none.rawlog" --out "$tmp/none" > "$tmp/none.txt" 2>&1; rc=$?
[ $rc -eq 2 ] || fail "missing file: exit $rc"
echo OK
