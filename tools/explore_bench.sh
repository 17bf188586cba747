#!/usr/bin/env bash
# The exploration benchmark (docs/exploration.md): both viewpoint strategies, nearest
# (explore_lite's) and information, on the same worlds, episodes and seed.
#   bash tools/explore_bench.sh [--episodes N] [--seed S] [--drive classical|hybrid] [--workers K]
# Worlds: the benchmark suite's multi-room worlds and the paper's worlds. Seed 1 is the
# validation set, seed 2 the test set (docs/results.md shows each seed it finds).
# Writes (then renders docs/results.md):
#   results/explore/seed<S>/<strategy>.json   activeslam_eval --mode explore's suite.json, with
#                                             commit and machine, less each episode's
#                                             coverage_over_time (the plot has it)
#   docs/img/explore_coverage_seed<S>.png     tools/coverage_plot.py of the two runs
# ACTIVESLAM_BUILD_DIR picks the build folder (default build/).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${ACTIVESLAM_BUILD_DIR:-build}
episodes=20 seed=2 drive=classical workers=2
while [ $# -gt 0 ]; do
  case $1 in
    --episodes|--seed|--drive|--workers)
      [ $# -ge 2 ] || { echo "explore_bench.sh: $1 needs a value" >&2; exit 2; }
      case $1 in --episodes) episodes=$2 ;; --seed) seed=$2 ;; --drive) drive=$2 ;; --workers) workers=$2 ;; esac
      shift 2 ;;
    *) echo "explore_bench.sh: unknown option '$1' (--episodes N, --seed S, --drive classical|hybrid, --workers K)" >&2
       exit 2 ;;
  esac
done
for n in "$episodes" "$seed" "$workers"; do
  [[ $n =~ ^[1-9][0-9]*$ ]] || { echo "explore_bench.sh: '$n' is not a positive number" >&2; exit 2; }
done
[[ $drive =~ ^(classical|hybrid)$ ]] || { echo "explore_bench.sh: --drive '$drive': expected classical or hybrid" >&2; exit 2; }
[ -x "$BUILD/activeslam_eval" ] || { echo "explore_bench.sh: $BUILD/activeslam_eval is missing; build first: bash tools/build.sh" >&2; exit 2; }
[ -x .venv/bin/python ] || { echo "explore_bench.sh: .venv is missing; set up first: bash tools/setup.sh" >&2; exit 2; }
worlds=(worlds/benchmark/office_two_rooms.yaml worlds/benchmark/office_four_rooms.yaml
        worlds/benchmark/floor_plan_20x15.yaml worlds/benchmark/corridor_network.yaml
        two_static four_static dynamic)
source tools/stamp.sh
stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
world_args=()
for w in "${worlds[@]}"; do world_args+=(--world "$w"); done
for strategy in nearest information; do
  echo "explore_bench.sh: $strategy ($drive), ${#worlds[@]} worlds x $episodes episodes, seed $seed" >&2
  "$BUILD/activeslam_eval" "${world_args[@]}" --mode explore --explore-strategy "$strategy" \
      --explore-drive "$drive" --episodes "$episodes" --seed "$seed" --workers "$workers" \
      --out "$stage/$strategy" 2>/dev/null | tail -n 1
done
.venv/bin/python tools/coverage_plot.py "$stage/nearest/suite.json" "$stage/information/suite.json" \
    --title "${#worlds[@]} worlds x $episodes episodes, seed $seed" --out "$stage/coverage.png"
mkdir -p "$stage/results"
for strategy in nearest information; do
  COMMIT="$commit" MACHINE="$machine" /usr/bin/python3 - "$stage/$strategy/suite.json" "$stage/results/$strategy.json" <<'PY'
import json, os, sys
src, dst = sys.argv[1:]
j = json.load(open(src))
for w in j["worlds"]:
    for r in w["per_episode"]:
        r.pop("coverage_over_time", None)
j["commit"], j["machine"] = os.environ["COMMIT"], os.environ["MACHINE"]
json.dump(j, open(dst, "w"), indent=1)
PY
done
# results/ changes only once every run has finished.
rm -rf "results/explore/seed$seed"
mkdir -p "results/explore/seed$seed" docs/img
cp "$stage/results/"*.json "results/explore/seed$seed/"
cp "$stage/coverage.png" "docs/img/explore_coverage_seed$seed.png"
bash tools/results.sh render
echo "explore_bench.sh: wrote results/explore/seed$seed and docs/img/explore_coverage_seed$seed.png (commit $commit, $machine)"
