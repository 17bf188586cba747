#!/usr/bin/env bash
# Reproduces the shipped models: trains, exports to ONNX, evaluates in C++ (OpenCV DNN, 200
# held-out random worlds) and writes the evaluation into each model card.
#   bash tools/make_models.sh [goal|paper|avoid|camera|fcrn ...]      (default: all five)
#   bash tools/make_models.sh --address HOST:PORT goal                (on a Ray cluster)
# The stages run as Ray tasks (tools/ray_pipeline.py, which holds the recipes): a local Ray
# of this machine's cores unless --address joins a cluster (docs/ray.md). Every training is a
# task of one CPU, all of a model's at once; the 200 evaluation episodes are sharded.
# Resumable: a run with its final q.pt is done and kept; a run without one continues from
# its last checkpoint (train_dqn.py --resume); a distillation with its q.pt is kept. Every
# stage's wall time on this machine goes to results/make_models.json (tools/results.sh
# renders it into docs/results.md); each card names the command and commit that built it.
set -euo pipefail
cd "$(dirname "$0")/.."
exec .venv/bin/python tools/ray_pipeline.py models "$@"
