#!/usr/bin/env bash
# activeslam_policy_eval on bad models: each must be refused with a non-zero exit that is not
# a crash, and a message naming the file and the problem.
# activeslam_run --mode d3qn must refuse them the same way, before it starts.
# usage: bad_model_cli.sh ACTIVESLAM_POLICY_EVAL MODELS_DIR ACTIVESLAM_RUN
set -u
eval_bin=$1; models=$2; run_bin=$3
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
fail=0
expect() {  # expect REGEX MODEL [TOOL ARGS...]
  if [ $# -gt 2 ]; then out=$("${@:3}" --model "$2" 2>&1); rc=$?
  else out=$("$eval_bin" --model "$2" --episodes 1 --quiet 2>&1); rc=$?; fi
  if [ "$rc" -eq 0 ] || [ "$rc" -ge 128 ] || ! grep -Eq -- "$1" <<<"$out"; then
    echo "FAIL: $2: exit $rc, expected /$1/: $out"; fail=1
  else
    echo "OK: $2: $out"
  fi
}
expect "nonexistent/m.yaml.*cannot open the model card" /nonexistent/m.onnx
# A truncated network beside an intact card: the hash catches it before OpenCV reads it.
cp "$models/d3qn_goal.yaml" "$T/d3qn_goal.yaml"
head -c 1000 "$models/d3qn_goal.onnx" > "$T/d3qn_goal.onnx"
expect "d3qn_goal.onnx.*onnx_fnv1a64.*differs from its card" "$T/d3qn_goal.onnx"
# A card that is not YAML at all.
printf '\x00\x01binary\xff garbage: [' > "$T/d3qn_goal.yaml"
expect "d3qn_goal.yaml.*(malformed YAML|must be a YAML map)" "$T/d3qn_goal.onnx"
# The paper-reward network under the goal-directed network's card.
cp "$models/d3qn_goal.yaml" "$T/d3qn_goal.yaml"
cp "$models/d3qn_paper.onnx" "$T/d3qn_goal.onnx"
expect "differs from its card" "$T/d3qn_goal.onnx"
expect "cannot use the planner.*nonexistent/m.yaml.*cannot open the model card" /nonexistent/m.onnx \
    "$run_bin" --world four_static --mode d3qn --quiet --out "$T/run"
[ ! -e "$T/run" ] || { echo "FAIL: activeslam_run started a run with a bad model"; fail=1; }
# The paper-reward network has no goal input: not for --mode d3qn.
expect "d3qn_paper.yaml.*reward.*trained without the goal" "$models/d3qn_paper.onnx" \
    "$run_bin" --world four_static --mode d3qn --quiet --out "$T/run"
# A card whose observation switch is not a boolean.
cp "$models/d3qn_goal.onnx" "$T/d3qn_goal.onnx"
sed 's/motion_compensated: true/motion_compensated: maybe/' "$models/d3qn_goal.yaml" > "$T/d3qn_goal.yaml"
expect "d3qn_goal.yaml:[0-9]+: observation.motion_compensated: expected true or false, got 'maybe'" "$T/d3qn_goal.onnx"
# Hybrid hand-over distances that contradict each other.
expect "hand-back distance \(0.9[0-9]* m\) must not be below the hand-over distance \(2" "$models/d3qn_paper.onnx" \
    "$run_bin" --world four_static --mode hybrid --hybrid-avoid-m 2 --quiet --out "$T/run"
[ ! -e "$T/run" ] || { echo "FAIL: activeslam_run started a run with bad hybrid distances"; fail=1; }
exit $fail
