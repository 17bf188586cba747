#!/usr/bin/env bash
# The learning pipeline end to end, small: train a D3QN for a few thousand steps, resume it,
# export it to ONNX with its card, and run it in C++ through OpenCV DNN (ctest python.train_smoke).
set -euo pipefail
BUILD=${1:?usage: smoke_test.sh BUILD_DIR}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
PY="$ROOT/.venv/bin/python"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
export ACTIVESLAM_BUILD_DIR="$BUILD"
for algo in dqn ddqn d3qn; do
  # ddqn with tools/compare_algos.sh's settings; dqn with spaced-out frames and a longer lidar
  # clip; d3qn with the weights' moving average and replay of failed worlds, keeping every
  # validated network
  extra=(--frame-offsets 0,1,3 --clip-range-m 6)
  [ $algo = ddqn ] && extra=(--reward paper --people-min 0 --people-max 1 --reward-scale 1 \
                             --lr-final-fraction 1 --sectors 24 --no-motion-compensated)
  [ $algo = d3qn ] && extra=(--ema-decay 0.99 --replay-failures 0.5 --keep-validated)
  "$PY" "$ROOT/tools/train_dqn.py" --algo $algo "${extra[@]}" --total-steps 3000 --learning-starts 500 \
      --checkpoint-steps 1600 --num-envs 8 --log-every-updates 20 --validation-episodes 8 \
      --out "$T/$algo" --no-progress
done
# Resume: a longer budget continues from the checkpoint instead of starting over.
"$PY" "$ROOT/tools/train_dqn.py" --algo d3qn --ema-decay 0.99 --replay-failures 0.5 --keep-validated --total-steps 4000 --learning-starts 500 \
    --checkpoint-steps 1600 --num-envs 8 --log-every-updates 20 --validation-episodes 8 \
    --out "$T/d3qn" --resume --no-progress | tee "$T/resume.log"
grep -q "resumed .* at step 3000" "$T/resume.log"
test "$(tail -n +2 "$T/d3qn/losses.csv" | wc -l)" -gt 5
test "$(tail -n +2 "$T/d3qn/episodes.csv" | wc -l)" -gt 5
# Replayed worlds: some world seed (the last column) has more than one episode; dqn has none.
test "$(tail -n +2 "$T/d3qn/episodes.csv" | cut -d, -f6 | sort | uniq -d | wc -l)" -gt 0
test "$(tail -n +2 "$T/dqn/episodes.csv" | cut -d, -f6 | sort | uniq -d | wc -l)" -eq 0
ls "$T/d3qn/tb"/events.* >/dev/null
test "$(wc -l < "$T/d3qn/validation_ema.csv")" -eq "$(wc -l < "$T/d3qn/validation.csv")"
mkdir "$T/models"
"$PY" "$ROOT/tools/export_onnx.py" "$T/d3qn/q.pt" --name smoke_d3qn --out-dir "$T/models" --built-by "bash tools/smoke_test.sh"
"$PY" "$ROOT/tools/export_onnx.py" "$T/dqn/q.pt" --name smoke_dqn --out-dir "$T/models"
# --built-by: the command and the commit in the card's training section (C++ loads it below).
grep -q '^  built_by: "bash tools/smoke_test.sh"$' "$T/models/smoke_d3qn.yaml"
grep -q "^  commit: \"$(git -C "$ROOT" rev-parse --short HEAD)\(-dirty\)\?\"$" "$T/models/smoke_d3qn.yaml"
if grep -q "built_by\|commit:" "$T/models/smoke_dqn.yaml"; then echo "a card without --built-by names one"; exit 1; fi
grep -q "frame_offsets: \[0, 1, 3\]" "$T/models/smoke_dqn.yaml"
grep -q "clip_range_m: 6.0" "$T/models/smoke_dqn.yaml"
grep -q "clip_range_m: 3.5" "$T/models/smoke_d3qn.yaml"
# An ensemble: a second d3qn (seed 2, convolutional) beside the first, one network of the mean
# Q-values.
"$PY" "$ROOT/tools/train_dqn.py" --algo d3qn --seed 2 --conv-channels 4 --total-steps 1500 --learning-starts 500 \
    --num-envs 8 --validation-episodes 0 --out "$T/d3qn_s2" --no-progress
"$PY" "$ROOT/tools/export_onnx.py" "$T/d3qn/q.pt" "$T/d3qn_s2/q.pt" --name smoke_ens --out-dir "$T/models"
grep -q "ensemble: 2" "$T/models/smoke_ens.yaml"
grep -q "member_2:" "$T/models/smoke_ens.yaml"
grep -q '\\"conv_channels\\": 4' "$T/models/smoke_ens.yaml"
# Re-scoring on more validation worlds: the kept snapshots one by one, and the ensemble.
test -e "$T/d3qn/validated/online_3000.pt" -a -e "$T/d3qn/validated/ema_4000.pt"
"$PY" "$ROOT/tools/validate.py" "$T/d3qn/validated/"*.pt --each --episodes 4 --csv "$T/rescore.csv" | tee "$T/rescore.log"
grep -q "best first (4 worlds" "$T/rescore.log"
test "$(tail -n +2 "$T/rescore.csv" | wc -l)" -eq 4
"$PY" "$ROOT/tools/validate.py" "$T/d3qn/q.pt" "$T/d3qn_s2/q.pt" --episodes 4 | grep -q "q.pt + .*score"
# --cpp scores through activeslam_policy_eval: the same worlds, the same line to the episode.
"$PY" "$ROOT/tools/validate.py" "$T/d3qn/q.pt" --episodes 6 > "$T/py_score.log"
"$PY" "$ROOT/tools/validate.py" "$T/d3qn/q.pt" --episodes 6 --cpp > "$T/cpp_score.log"
grep -q "score .* failed worlds" "$T/cpp_score.log"
diff "$T/py_score.log" "$T/cpp_score.log"
echo garbage > "$T/bad.pt"
if "$PY" "$ROOT/tools/validate.py" "$T/bad.pt" 2> "$T/bad_ck.err"; then echo "a corrupt checkpoint was scored"; exit 1; fi
grep -q "bad.pt: cannot read it as a train_dqn.py checkpoint" "$T/bad_ck.err"
# Distillation: two d3qn networks of one shape into one student, exported and checked below.
"$PY" "$ROOT/tools/distill.py" --teachers "$T/d3qn/q.pt,$T/d3qn/validated/online_3000.pt" --rounds 2 \
    --steps-per-round 800 --num-envs 8 --validation-episodes 4 --log-every-updates 2 --out "$T/distilled" --no-progress
test "$(tail -n +2 "$T/distilled/rounds.csv" | wc -l)" -eq 2
test "$(tail -n +2 "$T/distilled/losses.csv" | wc -l)" -gt 2
test -e "$T/distilled/validated/round_1.pt"
"$PY" "$ROOT/tools/export_onnx.py" "$T/distilled/best.pt" --name smoke_distilled --out-dir "$T/models"
grep -q "distilled (tools/distill.py) from the mean Q-values of 2 networks" "$T/models/smoke_distilled.yaml"
# The student carries what the card says of its teachers: it exports without their files.
mv "$T/d3qn/validated/online_3000.pt" "$T/online_3000.pt"
"$PY" "$ROOT/tools/export_onnx.py" "$T/distilled/best.pt" --name smoke_distilled --out-dir "$T/models"
grep -q "online_3000.pt" "$T/models/smoke_distilled.yaml"
mv "$T/online_3000.pt" "$T/d3qn/validated/online_3000.pt"
# A shipped network rebuilt from its ONNX graph and card (tools/import_onnx.py) teaches a
# student beside another network, weighted.
"$PY" "$ROOT/tools/import_onnx.py" "$T/models/smoke_distilled.onnx" --out "$T/imported.pt"
"$PY" "$ROOT/tools/distill.py" --teachers "$T/imported.pt,$T/d3qn/q.pt" --teacher-weights 3,1 --rounds 1 \
    --steps-per-round 400 --num-envs 8 --validation-episodes 4 --out "$T/distilled_w" --no-progress
"$PY" "$ROOT/tools/export_onnx.py" "$T/distilled_w/best.pt" --name smoke_distilled_w --out-dir "$T/models"
grep -q "weighted mean Q-values (weights 3,1) of 2 networks" "$T/models/smoke_distilled_w.yaml"
grep -q "imported: .*smoke_distilled.onnx, fnv1a64 0x" "$T/models/smoke_distilled_w.yaml"
# An ensemble rebuilt as its members teaches a narrower student; the student's card carries
# its own widths, so it can be rebuilt in turn. One member alone is refused.
"$PY" "$ROOT/tools/export_onnx.py" "$T/d3qn/q.pt" "$T/d3qn/validated/online_3000.pt" --name smoke_ens2 --out-dir "$T/models" \
    --built-by "bash tools/smoke_test.sh"
"$PY" "$ROOT/tools/import_onnx.py" "$T/models/smoke_ens2.onnx" --out "$T/ens2.pt"
"$PY" "$ROOT/tools/distill.py" --teachers "$T/ens2_member1.pt,$T/ens2_member2.pt" --student-hidden 16 \
    --student-stream-hidden 8 --rounds 1 --steps-per-round 400 --num-envs 8 --validation-episodes 4 \
    --out "$T/distilled_narrow" --no-progress
"$PY" "$ROOT/tools/export_onnx.py" "$T/distilled_narrow/best.pt" --name smoke_distilled_narrow --out-dir "$T/models"
grep -q "imported: \"member 2 of the 2 of .*smoke_ens2.onnx" "$T/models/smoke_distilled_narrow.yaml"
grep -q '^  settings: .*\\"hidden\\": 16, .*\\"stream_hidden\\": 8' "$T/models/smoke_distilled_narrow.yaml"
"$PY" "$ROOT/tools/import_onnx.py" "$T/models/smoke_distilled_narrow.onnx" --out "$T/narrow_back.pt"
if "$PY" "$ROOT/tools/distill.py" --teachers "$T/ens2_member1.pt,$T/d3qn/q.pt" --out "$T/bad_distilled" \
    --no-progress 2> "$T/bad_member.err"; then echo "one member of an ensemble taught alone"; exit 1; fi
grep -q "smoke_ens2.onnx) with weights \[0.5\]: all 2 must be there" "$T/bad_member.err"
if "$PY" "$ROOT/tools/distill.py" --teachers "$T/d3qn/q.pt,$T/d3qn_s2/q.pt" --out "$T/bad_distilled" \
    --no-progress 2> "$T/bad_distill.err"; then echo "teachers of two shapes were distilled"; exit 1; fi
grep -q "d3qn_s2/q.pt: conv_channels is 4" "$T/bad_distill.err"
# Networks of different observations cannot share one input: refused by name.
if "$PY" "$ROOT/tools/export_onnx.py" "$T/d3qn/q.pt" "$T/dqn/q.pt" --name smoke_bad --out-dir "$T/models" \
    2> "$T/bad.err"; then echo "an ensemble of different observations was exported"; exit 1; fi
grep -q "algo is 'dqn'" "$T/bad.err"
test ! -e "$T/models/smoke_bad.onnx"
for m in smoke_d3qn smoke_dqn smoke_ens smoke_distilled smoke_distilled_w smoke_distilled_narrow; do
  # OpenCV DNN against PyTorch's Q-values on the exported reference inputs, then episodes.
  "$BUILD/activeslam_policy_eval" --model "$T/models/$m.onnx" --parity | tee "$T/$m.parity"
  grep -q "within 1e-4" "$T/$m.parity"
  "$BUILD/activeslam_policy_eval" --model "$T/models/$m.onnx" --episodes 4 --quiet --out "$T/$m.json"
  grep -q '"episodes": 4' "$T/$m.json"
done
# Camera mode's networks, small: a D3QN on the camera's pseudo-scan, and the FCRN (render,
# train, loss plot, export), the depth network checked against PyTorch in C++.
"$PY" "$ROOT/tools/train_dqn.py" --algo d3qn --sensor camera --total-steps 1500 --learning-starts 500 \
    --checkpoint-steps 1600 --num-envs 8 --log-every-updates 20 --validation-episodes 4 \
    --out "$T/camera" --no-progress
"$PY" "$ROOT/tools/export_onnx.py" "$T/camera/q.pt" --name smoke_camera --out-dir "$T/models"
grep -q "sensor: camera" "$T/models/smoke_camera.yaml"
"$BUILD/activeslam_policy_eval" --model "$T/models/smoke_camera.onnx" --parity | grep -q "within 1e-4"
"$PY" "$ROOT/tools/train_fcrn.py" --train-frames 64 --test-frames 16 --epochs 2 --batch-size 16 \
    --out "$T/fcrn" --export smoke_fcrn --models-dir "$T/models" --no-progress
test "$(tail -n +2 "$T/fcrn/losses.csv" | wc -l)" -eq 2
test -s "$T/fcrn/fcrn_loss.png"
ls "$T/fcrn/tb"/events.* >/dev/null
"$BUILD/activeslam_depth_eval" --model "$T/models/smoke_fcrn.onnx" --parity | tee "$T/fcrn.parity"
"$BUILD/activeslam_depth_eval" --model "$T/models/smoke_fcrn.onnx" --frames 4 --out "$T/fcrn.json"
grep -q '"delta_1_25"' "$T/fcrn.json"
echo "smoke test passed"
