#!/usr/bin/env bash
# Writes the simulated SLAM datasets: MRPT rawlogs with ground truth (activeslam_simlog), the
# same files on every run. docs/slam.md describes them; tools/slam_vs_mrpt.sh runs them.
# usage: tools/make_slam_logs.sh OUTDIR [BUILD_DIR] [SEED]
#   SEED (default 1) seeds every log: 1 is the set tools/slam_vs_mrpt.sh scores, others
#   are for choosing settings on logs it does not score.
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 1 ] || { echo "usage: tools/make_slam_logs.sh OUTDIR [BUILD_DIR] [SEED]" >&2; exit 2; }
OUT=$1
B=${2:-build}
SEED=${3:-1}
[ -x "$B/activeslam_simlog" ] || { echo "make_slam_logs.sh: $B/activeslam_simlog is missing; build first: bash tools/build.sh" >&2; exit 2; }
mkdir -p "$OUT"
R=worlds/slam/routes

# name | world | route | activeslam_simlog overrides
LOGS=(
  "two_static|worlds/two_static.yaml|$R/two_static.yaml|"
  "four_static|worlds/four_static.yaml|$R/four_static.yaml|"
  "dynamic|worlds/dynamic.yaml|$R/dynamic.yaml|"
  # The loop at three lidar qualities (range noise with beam angle noise), odometry x1 and x3.
  "loop_office_r01_o1|worlds/slam/loop_office.yaml|$R/loop_office.yaml|--range-noise-m 0.01 --angle-noise-rad 0.001 --odom-noise-scale 1"
  "loop_office_r03_o1|worlds/slam/loop_office.yaml|$R/loop_office.yaml|--range-noise-m 0.03 --angle-noise-rad 0.003 --odom-noise-scale 1"
  "loop_office_r05_o1|worlds/slam/loop_office.yaml|$R/loop_office.yaml|--range-noise-m 0.05 --angle-noise-rad 0.005 --odom-noise-scale 1"
  "loop_office_r01_o3|worlds/slam/loop_office.yaml|$R/loop_office.yaml|--range-noise-m 0.01 --angle-noise-rad 0.001 --odom-noise-scale 3"
  "loop_office_r03_o3|worlds/slam/loop_office.yaml|$R/loop_office.yaml|--range-noise-m 0.03 --angle-noise-rad 0.003 --odom-noise-scale 3"
  "loop_office_r05_o3|worlds/slam/loop_office.yaml|$R/loop_office.yaml|--range-noise-m 0.05 --angle-noise-rad 0.005 --odom-noise-scale 3"
)
for entry in "${LOGS[@]}"; do
  IFS='|' read -r name world route extra <<< "$entry"
  # shellcheck disable=SC2086  # the overrides are separate words
  "$B/activeslam_simlog" --world "$world" --route "$route" --seed "$SEED" $extra --rawlog "$OUT/$name.rawlog"
done
