#!/usr/bin/env bash
# The soak benchmark: activeslam_soak (the full stack, activeslam_run's episodes back to back
# over the paper worlds, worlds/benchmark and random worlds) and tools/soak_vecenv.py (the
# training VecEnv with random actions), each for 10^6 steps on one pinned core, one after the
# other; then docs/results.md is rendered from the jsons. A benchmark, not a test (ctest runs
# both briefly: cli.soak 300 steps, python.soak_vecenv 4000).
#   bash tools/soak.sh [--steps N] [--vecenv-steps N] [--max-wall-s S] [--seed N] [--only full|vecenv]
# Writes results/soak.json, results/soak_vecenv.json (training's worlds) and
# results/soak_vecenv_mix.json (every layout of the generator), stamped with the commit and machine.
# --max-wall-s: the full-stack soak starts no episode after S seconds and reports the steps
# it made. ACTIVESLAM_BUILD_DIR picks the build folder (default build/).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${ACTIVESLAM_BUILD_DIR:-build}
steps=1000000 vecenv_steps=1000000 max_wall=0 seed=1 only=""
while [ $# -gt 0 ]; do
  case $1 in
    --steps) steps=$2; shift 2 ;;
    --vecenv-steps) vecenv_steps=$2; shift 2 ;;
    --max-wall-s) max_wall=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    *) echo "soak.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
[ -x "$BUILD/activeslam_soak" ] || { echo "soak.sh: build $BUILD/activeslam_soak first" >&2; exit 2; }

# The stamp, as tools/results.sh writes it.
commit=$(git rev-parse --short HEAD)
[ -z "$(git status --porcelain -- . ':!results')" ] || commit="$commit-dirty"
model=$(sed -n 's/^model name[[:space:]]*:[[:space:]]*//p' /proc/cpuinfo | head -n 1)
machine="${model:-unknown CPU}, $(nproc) cores"

mkdir -p results
if [ "$only" != vecenv ]; then
  nice taskset -c 0 "$BUILD/activeslam_soak" --steps "$steps" --seed "$seed" --max-wall-s "$max_wall" \
      --out results/soak.json --commit "$commit" --machine "$machine"
fi
if [ "$only" != full ]; then
  ACTIVESLAM_BUILD_DIR=$BUILD nice taskset -c 0 .venv/bin/python tools/soak_vecenv.py \
      --steps "$vecenv_steps" --seed "$seed" --out results/soak_vecenv.json \
      --commit "$commit" --machine "$machine"
  ACTIVESLAM_BUILD_DIR=$BUILD nice taskset -c 0 .venv/bin/python tools/soak_vecenv.py \
      --steps "$vecenv_steps" --seed "$seed" --layout mix --out results/soak_vecenv_mix.json \
      --commit "$commit" --machine "$machine"
fi
bash tools/results.sh render
