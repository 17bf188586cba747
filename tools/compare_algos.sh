#!/usr/bin/env bash
# The paper's comparison (its Figs. 3 and 4): DQN, DDQN and D3QN, three seeds each, the same
# settings and step budget, on the paper's obstacle-avoidance reward; then the plots.
# The settings are pinned to the recipe of the time the figures were made (24 sectors, no
# motion compensation, 0-1 people, no reward scaling or LR decay), not the shipped one.
#   bash tools/compare_algos.sh [STEPS_PER_RUN] [RUNS_DIR]
# Runs two trainings at a time (JOBS=2, one per core); about 25 min here for 500k steps.
set -euo pipefail
cd "$(dirname "$0")/.."
STEPS=${1:-500000}
RUNS=${2:-runs/compare}
JOBS=${JOBS:-2}
mkdir -p "$RUNS"
for seed in 1 2 3; do for algo in dqn ddqn d3qn; do echo "$algo $seed"; done; done |
  xargs -P "$JOBS" -L 1 sh -c '.venv/bin/python tools/train_dqn.py --algo "$0" --reward paper \
      --seed "$1" --total-steps '"$STEPS"' --people-min 0 --people-max 1 --reward-scale 1 \
      --lr-final-fraction 1 --sectors 24 --no-motion-compensated --eps-fraction 0.3 \
      --validation-episodes 0 --out '"$RUNS"'/"$0"_paper_s"$1" --no-progress \
      > '"$RUNS"'/"$0"_paper_s"$1".log 2>&1 && tail -n 1 '"$RUNS"'/"$0"_paper_s"$1".log'
# Each final network, exported and evaluated in C++ (OpenCV DNN) on 200 held-out worlds.
for d in "$RUNS"/*_paper_s*/; do
  name=$(basename "$d")
  .venv/bin/python tools/export_onnx.py "$d/q.pt" --name "$name" --out-dir "$d/model" > /dev/null
  build/activeslam_policy_eval --model "$d/model/$name.onnx" --episodes 200 --quiet --out "$d/eval.json"
done
.venv/bin/python tools/plot_training.py "$RUNS" --out docs/img
