#!/usr/bin/env bash
# lcmlog -> MCAP -> activeslam_rawlog --bag: a short run exported (by activeslam_run --mcap and
# by activeslam_export, the same bytes) and SLAM run again on the MCAP gives the run's SLAM
# trajectory within 1 mm at the same stamps; bad bags are errors naming the topic or file.
# usage: ros_roundtrip_test.sh BUILD_DIR
set -uo pipefail
B=$1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$B/activeslam_run" --world four_static --seed 3 --max-steps 60 --quiet --mcap --out "$tmp/run" \
    > "$tmp/run.txt" 2>&1 || fail "activeslam_run --mcap: $(cat "$tmp/run.txt")"
[ -s "$tmp/run/run.mcap" ] || fail "activeslam_run --mcap wrote no run.mcap"
"$B/activeslam_export" --log "$tmp/run/run.lcmlog" --out "$tmp/x.mcap" > "$tmp/export.txt" 2>&1 ||
  fail "activeslam_export: $(cat "$tmp/export.txt")"
cat "$tmp/export.txt"
cmp -s "$tmp/run/run.mcap" "$tmp/x.mcap" || fail "activeslam_export and activeslam_run --mcap wrote different files"
grep -q "/scan [0-9]" "$tmp/export.txt" || fail "the export names no /scan messages"

"$B/activeslam_rawlog" --bag "$tmp/x.mcap" --seed 3 --out "$tmp/imp" > "$tmp/imp.txt" 2>&1 ||
  fail "activeslam_rawlog --bag: $(cat "$tmp/imp.txt")"
cat "$tmp/imp.txt"
a=$tmp/run/trajectory_slam.tum; b=$tmp/imp/trajectory_slam.tum
[ "$(wc -l < "$a")" -ge 50 ] || fail "the run's trajectory has $(wc -l < "$a") poses"
[ "$(wc -l < "$a")" -eq "$(wc -l < "$b")" ] || fail "$(wc -l < "$a") poses in the run, $(wc -l < "$b") from the bag"
paste -d' ' "$a" "$b" | awk '
  { if ($1 != $9) { print "stamps differ on line " NR ": " $1 " vs " $9; bad = 1; exit }
    d = sqrt(($2 - $10)^2 + ($3 - $11)^2); if (d > max) max = d }
  END { if (bad) exit 1; printf "round trip: %d poses, largest position difference %.6f m\n", NR, max
        exit !(max <= 0.001) }' || fail "the trajectory from the bag is not the run's within 1 mm"
# The same as a rosbag2 folder (metadata.yaml and FOLDER_0.mcap): the same trajectory.
"$B/activeslam_export" --quiet --log "$tmp/run/run.lcmlog" --out "$tmp/bag2" ||
  fail "activeslam_export to a folder"
cmp -s "$tmp/x.mcap" "$tmp/bag2/bag2_0.mcap" || fail "the folder's MCAP file differs from the single file"
"$B/activeslam_rawlog" --bag "$tmp/bag2" --seed 3 --out "$tmp/imp2" > "$tmp/imp2.txt" 2>&1 ||
  fail "activeslam_rawlog --bag FOLDER: $(cat "$tmp/imp2.txt")"
cmp -s "$b" "$tmp/imp2/trajectory_slam.tum" || fail "the folder gives another trajectory than the file"
grep -q '"from": "tf"' "$tmp/imp/metrics.json" || fail "the lidar mount did not come from /tf"
grep -q '"from": "/initialpose"' "$tmp/imp/metrics.json" || fail "the start did not come from /initialpose"
grep -q '"ate_rmse_m"' "$tmp/imp/metrics.json" || fail "no ATE against /ground_truth"

# Bad bags: a missing topic, a topic of another type, a truncated file, not a bag.
expect() {  # expect NAME NEEDLE ARGS...
  local name=$1 needle=$2; shift 2
  "$B/activeslam_rawlog" "$@" --out "$tmp/bad" > "$tmp/$name.txt" 2>&1; local rc=$?
  [ $rc -eq 2 ] || fail "$name: exit $rc, not 2: $(cat "$tmp/$name.txt")"
  grep -qF -- "$needle" "$tmp/$name.txt" || fail "$name: the error does not say '$needle': $(cat "$tmp/$name.txt")"
  echo "$name: $(tail -1 "$tmp/$name.txt")"
}
expect missing_topic "no topic '/base_scan'" --bag "$tmp/x.mcap" --scan-topic /base_scan
expect wrong_type "topic '/cmd_vel' is of type 'geometry_msgs/msg/Twist', not nav_msgs/Odometry" \
  --bag "$tmp/x.mcap" --odom-topic /cmd_vel
head -c $(( $(stat -c %s "$tmp/x.mcap") / 2 )) "$tmp/x.mcap" > "$tmp/cut.mcap"
expect truncated "$tmp/cut.mcap: truncated" --bag "$tmp/cut.mcap"
head -c $(( $(stat -c %s "$tmp/x.mcap") - 3 )) "$tmp/x.mcap" > "$tmp/cut_end.mcap"
expect truncated_end "$tmp/cut_end.mcap: truncated" --bag "$tmp/cut_end.mcap"
expect not_a_bag "$tmp/run/metrics.json: neither" --bag "$tmp/run/metrics.json"
expect both_inputs "give one input" --bag "$tmp/x.mcap" --rawlog "$tmp/x.mcap" 
"$B/activeslam_export" --log "$tmp/none.lcmlog" --out "$tmp/y.mcap" > "$tmp/e.txt" 2>&1; rc=$?
[ $rc -eq 2 ] && grep -q "none.lcmlog" "$tmp/e.txt" || fail "export of a missing log: exit $rc: $(cat "$tmp/e.txt")"
"$B/activeslam_run" --world four_static --no-log --mcap --out "$tmp/r2" > "$tmp/e.txt" 2>&1; rc=$?
[ $rc -ne 0 ] && grep -q "mcap" "$tmp/e.txt" || fail "--mcap with --no-log: exit $rc: $(cat "$tmp/e.txt")"
echo "PASS"
