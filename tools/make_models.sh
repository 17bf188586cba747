#!/usr/bin/env bash
# Reproduces the shipped models: trains, exports to ONNX, evaluates in C++ (OpenCV DNN, 200
# held-out random worlds) and writes the evaluation into each model card.
#   bash tools/make_models.sh [goal|paper|avoid|camera|fcrn ...]      (default: all five)
# d3qn_goal: two networks trained side by side (one per core, about 45 min): tools/train_dqn.py's
# defaults (72 motion-compensated sectors, worlds with 1-2 people, 2.4M steps, 256/128 wide)
# with 5 stacked frames, the weights' moving average, and replay of failed worlds, 30% of the
# episodes in one and 50% in the other; the mean of their Q-values then teaches one narrower
# network (128/64, random start; 6 DAgger rounds of 250k states, 3 epochs each; 15 min alone
# on the machine with 2 torch threads, so about an hour in all), 4x faster in OpenCV, which
# ships.
# d3qn_paper: one network distilled (tools/distill.py, 11-25 min each) in two steps from seven
# networks trained the same way, seeds 2 to 8 (38-50 min each, two side by side): the same
# observation on the paper reward with gamma 0.995 (a collision's loss of the rest of the
# episode weighs more), worlds with 1-2 people, frames 0, 1, 2, 4 and 8 steps back, a 0.10 m
# collision margin in training, the moving average, replay of failed worlds (50%), a
# convolutional front (16 channels), 2.1M steps, validated on 128 worlds every 150k steps (its
# episodes run to 500 steps), every validated network kept. The teachers are the final
# (2.1M-step) networks, online for seeds 2, 3 and 7, the moving average for 4, 5, 6 and 8:
# of the snapshots scored on 512 more validation worlds (2^61 + 1000 on), each run's best.
# The mean of seeds 2-6 teaches a student; that student, weighted 5, beside seeds 7 and 8
# teaches two students (DAgger seeds 1 and 2); the equal mean of those three teaches the
# network shipped. An ensemble is as good as its student but slower in OpenCV.
# The shipped d3qn_goal and d3qn_paper cards name teachers rebuilt from ONNX files by
# tools/import_onnx.py (equal to them within 1e-5): this script trains every teacher from
# scratch instead, so its networks are the same recipe but not bit-identical to the shipped
# files.
# d3qn_avoid: the hybrid mode's avoidance network, a paper-reward D3QN of 3 frames, 1.5M
# steps, none of the above but gamma 0.995 (the hybrid's rollout check was tuned with it).
# d3qn_camera: the goal recipe on the camera's pseudo-scan of the true depth (camera mode).
# fcrn_depth: tools/train_fcrn.py's defaults (12,000 rendered frames, 5 epochs).
# Each ships the network that scored best on the validation worlds (best.pt), which are
# neither training worlds nor the evaluation's.
# Resumable: a run with its final q.pt is done and kept; a run without one continues from
# its last checkpoint (train_dqn.py --resume); a distillation with its q.pt is kept. Every
# stage's wall time on this machine goes to results/make_models.json (tools/results.sh
# renders it into docs/results.md); each card names the command and commit that built it.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=.venv/bin/python
TIMES=results/make_models.json
mkdir -p runs results
# One stage's record: model, stage, wall seconds, and how: run, resumed (from its checkpoint)
# or kept (done before: the time it took then stays).
record() {
  "$PY" - "$TIMES" "$@" <<'PYEOF'
import json, os, platform, subprocess, sys
path, model, stage, wall_s, how = sys.argv[1:6]
d = json.load(open(path)) if os.path.exists(path) else {"stages": []}
new = {"model": model, "stage": stage, "wall_s": int(wall_s), "how": how}
old = [i for i, x in enumerate(d["stages"]) if (x["model"], x["stage"]) == (model, stage)]
if not old:
    d["stages"].append(new)
elif how != "kept":  # a stage done before keeps the time it took then
    d["stages"][old[0]] = new
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "unknown CPU")
d["machine"] = f"{cpu}, {os.cpu_count()} cores"
d["commit"] = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
json.dump(d, open(path + ".tmp", "w"), indent=2)
os.replace(path + ".tmp", path)
PYEOF
}
# timed MODEL STAGE CMD...: runs CMD and records its wall time.
timed() {
  local model=$1 stage=$2; shift 2
  local t0=$SECONDS
  "$@"
  record "$model" "$stage" $((SECONDS - t0)) "${HOW:-run}"
}
for which in "${@:-goal paper avoid camera fcrn}"; do
  for r in $which; do
    built_by="bash tools/make_models.sh $r"
    if [ "$r" = fcrn ]; then
      # The depth network of camera mode: train (or keep runs/fcrn_s1), export, check.
      if [ -f runs/fcrn_s1/fcrn.pt ]; then record fcrn train 0 kept
      else timed fcrn train $PY tools/train_fcrn.py --out runs/fcrn_s1 --no-progress > runs/fcrn_s1.log 2>&1; fi
      $PY tools/train_fcrn.py --epochs 0 --out runs/fcrn_s1 --export fcrn_depth
      build/activeslam_depth_eval --parity
      continue
    fi
    # runs: the network's members, "folder|flags" each; unfinished ones train side by side.
    # stages: "student|teachers|flags" distillations (tools/distill.py) in order after the
    # training, each student may teach the next; set, the last student ships, not the members.
    stages=()
    case $r in
      goal) runs=("runs/goal_st5_plr3_ema_s1|--replay-failures 0.3" "runs/goal_st5_plr5_ema_s1|--replay-failures 0.5")
            args=(--reward goal --stack 5 --ema-decay 0.9995)
            stages=("runs/distill_goal_h128_r6_s2|runs/goal_st5_plr3_ema_s1/best.pt,runs/goal_st5_plr5_ema_s1/best.pt|--student-hidden 128 --student-stream-hidden 64 --rounds 6 --epochs 3 --seed 2 --torch-threads 2") ;;
      paper) runs=("runs/paper_conv16_pm1_s2|--seed 2" "runs/paper_conv16_pm1_s3|--seed 3"
                   "runs/paper_conv16_pm1_s4|--seed 4" "runs/paper_conv16_pm1_s5|--seed 5"
                   "runs/paper_conv16_pm1_s6|--seed 6" "runs/paper_conv16_pm1_s7|--seed 7"
                   "runs/paper_conv16_pm1_s8|--seed 8")
             args=(--reward paper --gamma 0.995 --people-min 1 --total-steps 2100000 --eps-fraction 0.17
                   --validation-episodes 128 --validate-steps 150000 --stack 5
                   --frame-offsets 0,1,2,4,8 --collision-margin-m 0.1 --ema-decay 0.9995
                   --replay-failures 0.5 --conv-channels 16 --keep-validated)
             v=validated
             t5=runs/paper_conv16_pm1_s2/$v/online_2100000.pt,runs/paper_conv16_pm1_s3/$v/online_2100000.pt
             t5+=,runs/paper_conv16_pm1_s4/$v/ema_2100000.pt,runs/paper_conv16_pm1_s5/$v/ema_2100000.pt
             t5+=,runs/paper_conv16_pm1_s6/$v/ema_2100000.pt
             # Then that student (weight 5, for its five) beside seeds 7 and 8, twice (DAgger
             # seeds 1 and 2), and the shipped network: the equal mean of those three students.
             s78=runs/paper_conv16_pm1_s7/$v/online_2100000.pt,runs/paper_conv16_pm1_s8/$v/ema_2100000.pt
             stages=("runs/distill_paper_5t|$t5|"
                     "runs/distill_paper_7t_s1|runs/distill_paper_5t/best.pt,$s78|--teacher-weights 5,1,1 --seed 1"
                     "runs/distill_paper_7t_s2|runs/distill_paper_5t/best.pt,$s78|--teacher-weights 5,1,1 --seed 2"
                     "runs/distill_paper_students_s3|runs/distill_paper_7t_s1/best.pt,runs/distill_paper_7t_s2/best.pt,runs/distill_paper_5t/best.pt|--seed 3") ;;
      avoid) runs=("runs/d3qn_paper_s1|")
             args=(--reward paper --gamma 0.995 --people-min 0 --total-steps 1500000 --eps-fraction 0.24
                   --validation-episodes 128 --validate-steps 150000) ;;
      camera) runs=("runs/d3qn_camera_s1|"); args=(--reward goal --sensor camera) ;;
      *) echo "make_models.sh: unknown model '$r' (goal, paper, avoid, camera, fcrn)"; exit 2 ;;
    esac
    nets=(); pids=(); names=()
    t0=$SECONDS
    for m in "${runs[@]}"; do
      run=${m%%|*}; read -ra extra <<< "${m#*|}"
      nets+=("$run/best.pt")
      if [ -f "$run/q.pt" ]; then record "$r" "train $run" 0 kept; continue; fi
      how=run; [ -f "$run/checkpoint.pt" ] && how=resumed
      mkdir -p "$run"
      $PY tools/train_dqn.py --algo d3qn --seed 1 "${args[@]}" "${extra[@]}" \
          --out "$run" --resume --no-progress >> "$run.log" 2>&1 &
      pids+=($!); names+=("$run|$how")
    done
    # Side by side: each run's time is the wall time to its end, taken as each one ends.
    declare -A name_of=()
    for k in "${!pids[@]}"; do name_of[${pids[$k]}]=${names[$k]}; done
    while [ ${#name_of[@]} -gt 0 ]; do
      rc=0; wait -n -p ended "${!name_of[@]}" || rc=$?
      n=${name_of[$ended]}; unset "name_of[$ended]"
      [ $rc -eq 0 ] || { echo "make_models.sh: training ${n%%|*} failed, see ${n%%|*}.log"; exit 1; }
      record "$r" "train ${n%%|*}" $((SECONDS - t0)) "${n#*|}"
    done
    for st in "${stages[@]}"; do
      student=${st%%|*}; rest=${st#*|}; read -ra flags <<< "${rest#*|}"
      if [ -f "$student/q.pt" ]; then record "$r" "distill $student" 0 kept
      else
        timed "$r" "distill $student" $PY tools/distill.py --teachers "${rest%%|*}" "${flags[@]}" \
            --out "$student" --no-progress > "$student.log" 2>&1 \
          || { echo "make_models.sh: distilling $student failed, see $student.log"; exit 1; }
      fi
      nets=("$student/best.pt"); run=$student
    done
    timed "$r" "export and evaluate" bash -c '
      set -e
      "$0" tools/export_onnx.py "${@:4}" --name "d3qn_$1" --built-by "$3"
      build/activeslam_policy_eval --model "models/d3qn_$1.onnx" --episodes 200 --out "$2/eval.json"
      "$0" tools/export_onnx.py "${@:4}" --name "d3qn_$1" --built-by "$3" --evaluation "$2/eval.json"
      build/activeslam_policy_eval --model "models/d3qn_$1.onnx" --parity' \
      "$PY" "$r" "$run" "$built_by" "${nets[@]}"
  done
done
