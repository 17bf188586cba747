#!/usr/bin/env bash
# Reproduces the shipped models: trains, exports to ONNX, evaluates in C++ (OpenCV DNN, 200
# held-out random worlds) and writes the evaluation into each model card.
#   bash tools/make_models.sh [goal|paper ...]      (default: both)
# d3qn_goal: tools/train_dqn.py's defaults (72 motion-compensated sectors, worlds with 1-2
# people, 2.4M steps; about 25 min to the shipped network here, with other runs beside it).
# d3qn_paper: the same observation on the paper reward with gamma 0.995 (a collision's loss
# of the rest of the episode weighs more), worlds with 0-2 people, 1.5M steps, validated on
# 128 worlds every 150k steps (its episodes run to 500 steps).
# Each ships the network that scored best on the validation worlds (best.pt), which are
# neither training worlds nor the evaluation's.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=.venv/bin/python
for which in "${@:-goal paper}"; do
  for r in $which; do
    case $r in
      goal) run=runs/d3qn_goal_s1; args=(--reward goal) ;;
      paper) run=runs/d3qn_paper_s1
             args=(--reward paper --gamma 0.995 --people-min 0 --total-steps 1500000 --eps-fraction 0.24
                   --validation-episodes 128 --validate-steps 150000) ;;
      *) echo "make_models.sh: unknown model '$r' (goal, paper)"; exit 2 ;;
    esac
    [ -f "$run/best.pt" ] || $PY tools/train_dqn.py --algo d3qn --seed 1 "${args[@]}" --out "$run"
    $PY tools/export_onnx.py "$run/best.pt" --name "d3qn_$r"
    build/activeslam_policy_eval --model "models/d3qn_$r.onnx" --episodes 200 --out "$run/eval.json"
    $PY tools/export_onnx.py "$run/best.pt" --name "d3qn_$r" --evaluation "$run/eval.json"
    build/activeslam_policy_eval --model "models/d3qn_$r.onnx" --parity
  done
done
