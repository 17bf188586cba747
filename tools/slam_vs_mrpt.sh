#!/usr/bin/env bash
# activeslam's FastSLAM beside MRPT's own rbpf-slam on rawlogs with ground truth: the simulated
# logs (tools/make_slam_logs.sh) and every 2D-laser log with ground truth that mrpt-common
# ships. A benchmark, not a test: prints one table per log and a summary, and writes
# OUT/slam_vs_mrpt.json stamped with the commit and the machine (docs/slam.md).
#
# usage: tools/slam_vs_mrpt.sh [--logs DIR] [--out DIR] [--build DIR] [--only REGEX] [--seeds LIST]
#   --logs DIR    the simulated logs (DIR/*.rawlog with *.rawlog.GT.txt); default: written
#                 afresh into OUT/logs by tools/make_slam_logs.sh
#   --out DIR     default build/slam_vs_mrpt (emptied first)
#   --only REGEX  run only the logs whose name matches
#   --seeds LIST  comma-separated seeds (default 1,2,3): each tool runs once per seed (ours
#                 --seed, rbpf-slam RANDOM_SEED) and the table gives the median and the range;
#                 a particle filter's ATE on one log varies by a factor of two or more by seed
#
# rbpf-slam runs MRPT's stock ICP configuration, gridmapping_RBPF_ICPbased_intel.ini, with only
# its paths and outputs changed: rawlog_file, logOutput_dir, no window, no 3D scenes or map
# images, console verbosity ERROR, and RANDOM_SEED set to the run's seed.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
LOGS="" OUT=build/slam_vs_mrpt B=build ONLY="" SEEDS=1,2,3
while [ $# -gt 0 ]; do
  case $1 in
    --logs) LOGS=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    --build) B=$2; shift 2 ;;
    --only) ONLY=$2; shift 2 ;;
    --seeds) SEEDS=$2; shift 2 ;;
    *) echo "slam_vs_mrpt.sh: unknown option '$1' (see the usage at the top of the script)" >&2; exit 2 ;;
  esac
done
[[ $SEEDS =~ ^[0-9]+(,[0-9]+)*$ ]] || { echo "slam_vs_mrpt.sh: --seeds: expected comma-separated integers, got '$SEEDS'" >&2; exit 2; }
INI=/usr/share/mrpt/config_files/rbpf-slam/gridmapping_RBPF_ICPbased_intel.ini
MRPT_LOGS=/usr/share/mrpt/datasets/graphslam-engine-demos/action_observations_map
for tool in rbpf-slam rawlog-edit; do
  command -v $tool > /dev/null || { echo "slam_vs_mrpt.sh: $tool is missing: apt-get install mrpt-apps (tools/setup.sh)" >&2; exit 2; }
done
[ -f "$INI" ] || { echo "slam_vs_mrpt.sh: $INI is missing: apt-get install mrpt-common" >&2; exit 2; }
[ -x "$B/activeslam_rawlog" ] || { echo "slam_vs_mrpt.sh: $B/activeslam_rawlog is missing; build first: bash tools/build.sh" >&2; exit 2; }
PY=python3
[ -x .venv/bin/python ] && PY=.venv/bin/python

rm -rf "$OUT"
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
if [ -z "$LOGS" ]; then
  LOGS=$OUT/logs
  bash tools/make_slam_logs.sh "$LOGS" "$B" > "$OUT/make_slam_logs.txt"
fi
LOGS=$(cd "$LOGS" && pwd)

# The stamp names the tree that was measured.
source tools/stamp.sh

now() { date +%s.%N; }
# run NAME TOOL CMD...: runs CMD with its output in RUN/TOOL.txt, its wall time and status beside.
run() {
  local dir=$1 tool=$2; shift 2
  local t0 rc=0; t0=$(now)
  "$@" < /dev/null > "$dir/$tool.txt" 2>&1 || rc=$?
  awk -v a="$t0" -v b="$(now)" 'BEGIN { printf "%.3f\n", b - a }' > "$dir/$tool.wall_s"
  echo $rc > "$dir/$tool.rc"
  [ $rc -eq 0 ] || echo "slam_vs_mrpt.sh: $tool failed on $(basename "$dir") (exit $rc): see $dir/$tool.txt" >&2
}

t_start=$(now)
logs=("$LOGS"/*.rawlog "$MRPT_LOGS/simul.rawlog" "$MRPT_LOGS/range_030_bearing_015.rawlog")
for f in "${logs[@]}"; do
  [ -f "$f" ] || continue
  name=$(basename "$f" .rawlog)
  [ -z "$ONLY" ] || [[ $name =~ $ONLY ]] || continue
  [ -f "$f.GT.txt" ] || { echo "slam_vs_mrpt.sh: $f has no ground truth $f.GT.txt; skipped" >&2; continue; }
  d=$OUT/runs/$name
  mkdir -p "$d"
  cp "$f.GT.txt" "$d/gt.txt"
  (cd "$d" && rawlog-edit --list-timestamps -i "$f" > /dev/null 2>&1 && mv out.txt all_stamps.txt)
  grep CObservation2DRangeScan "$d/all_stamps.txt" | cut -d' ' -f1 > "$d/stamps.txt"
  echo "== $name: $(wc -l < "$d/stamps.txt") scans" >&2
  for seed in ${SEEDS//,/ }; do
    r=$d/s$seed
    mkdir -p "$r"
    run "$r" ours "$B/activeslam_rawlog" --rawlog "$f" --gt "$f.GT.txt" --out "$r/ours" --seed "$seed"
    sed -E -e "s#^rawlog_file[[:space:]]*=.*#rawlog_file=$f#" \
           -e "s#^logOutput_dir[[:space:]]*=.*#logOutput_dir=$r/mrpt#" \
           -e "s#^SHOW_PROGRESS_IN_WINDOW[[:space:]]*=.*#SHOW_PROGRESS_IN_WINDOW=0#" \
           -e "s#^SAVE_3D_SCENE[[:space:]]*=.*#SAVE_3D_SCENE=0#" \
           -e "s#^SAVE_MAP_IMAGES[[:space:]]*=.*#SAVE_MAP_IMAGES=0#" \
           -e "s#^verbosity_level[[:space:]]*=.*#verbosity_level=ERROR#" \
           -e "s#^\[MappingApplication\]\r?\$#[MappingApplication]\nverbosity=ERROR\nRANDOM_SEED=$seed#" \
           "$INI" > "$r/rbpf-slam.ini"
    run "$r" mrpt rbpf-slam "$r/rbpf-slam.ini" "$f"
  done
done
[ -d "$OUT/runs" ] || { echo "slam_vs_mrpt.sh: no logs to run" >&2; exit 2; }
total=$(awk -v a="$t_start" -v b="$(now)" 'BEGIN { printf "%.0f", b - a }')
"$PY" tools/slam_vs_mrpt.py --runs "$OUT/runs" --json "$OUT/slam_vs_mrpt.json" \
  --commit "$commit" --machine "$machine"
echo "slam_vs_mrpt.sh: $total s for the runs; outputs in $OUT (commit $commit, $machine)"
