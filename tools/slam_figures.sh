#!/usr/bin/env bash
# Regenerates the SLAM figures in docs/img/ and prints the figures quoted in docs/slam.md:
# the three paper worlds (seed 1) and MRPT's two rawlog datasets.
# usage: tools/slam_figures.sh [BUILD_DIR]   (after tools/build.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
B=${1:-build}
D=/usr/share/mrpt/datasets
out=$(mktemp -d)
mkdir -p docs/img
for w in two_static four_static dynamic; do
  "$B/activeslam_run" --world $w --seed 1 --quiet --no-log --out "$out/$w"
  cp "$out/$w/map.png" "docs/img/map_$w.png"
  echo "$w: $(tr -d '\n ' < "$out/$w/metrics.json" | grep -o '"ate_rmse_m":[^,]*\|"odom_ate_rmse_m":[^,]*\|"map_precision":[^,]*\|"map_recall":[^,]*' | tr '\n' ' ')"
done
"$B/activeslam_rawlog" --rawlog "$D/2006-01ENE-21-SENA_Telecom Faculty_one_loop_only.rawlog" --out "$out/telecom"
cp "$out/telecom/map.png" docs/img/map_rawlog_telecom.png
"$B/activeslam_rawlog" --rawlog "$D/graphslam-engine-demos/action_observations_map/simul.rawlog" --out "$out/simul"
cp "$out/simul/map.png" docs/img/map_rawlog_simul.png
rm -rf "$out"
