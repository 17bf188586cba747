#!/usr/bin/env bash
# Reproduces the shipped models: trains, exports to ONNX, evaluates in C++ (OpenCV DNN, 200
# held-out random worlds) and writes the evaluation into each model card.
#   bash tools/make_models.sh [goal|paper ...]      (default: both)
# d3qn_goal: tools/train_dqn.py's defaults (1.2M steps; 15-20 min here, two runs at a time).
# d3qn_paper: the same recipe on the paper reward with gamma 0.995 (a collision's loss of the
# rest of the episode weighs more), 1M steps.
# Each ships the network that scored best on the validation worlds (best.pt), which are
# neither training worlds nor the evaluation's.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=.venv/bin/python
for which in "${@:-goal paper}"; do
  for r in $which; do
    case $r in
      goal) run=runs/d3qn_goal_s1; args=(--reward goal) ;;
      paper) run=runs/d3qn_paper_g995_s1; args=(--reward paper --gamma 0.995 --total-steps 1000000) ;;
      *) echo "make_models.sh: unknown model '$r' (goal, paper)"; exit 2 ;;
    esac
    [ -f "$run/best.pt" ] || $PY tools/train_dqn.py --algo d3qn --seed 1 "${args[@]}" --out "$run"
    $PY tools/export_onnx.py "$run/best.pt" --name "d3qn_$r"
    build/activeslam_policy_eval --model "models/d3qn_$r.onnx" --episodes 200 --out "$run/eval.json"
    $PY tools/export_onnx.py "$run/best.pt" --name "d3qn_$r" --evaluation "$run/eval.json"
    build/activeslam_policy_eval --model "models/d3qn_$r.onnx" --parity
  done
done
